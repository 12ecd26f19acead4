// The page's options panel: a control for each option the page reads (the
// keys that reach the shader, and MOUSE_MODE), made from site.json's table.
// A change goes into the URL, so a link shares what is shown, and through
// the same check as the URL's (options.js): a value the check refuses is
// not applied, and its message is shown under the controls.

import { formatNumber } from './options.js';

// Steps of a slider over a number's range.
const SLIDER_STEPS = 1000;
// Significant digits a dragged number keeps in the URL.
const URL_DIGITS = 4;

// Whether the page itself reads `option` (the window-only keys, such as
// RENDER_SCALE or FRAME_BUDGET_MS, it takes and leaves be).
export function pageReads(option) {
  return option.reach !== 'host' || option.key === 'MOUSE_MODE';
}

// A number's slider spans its range evenly, or by ratio where it spans
// three decades or more (WALL_RADIUS).
function sliderScale(option) {
  if (option.min > 0 && option.max / option.min >= 1000) {
    const ratio = Math.log(option.max / option.min);
    return {
      toSlider: (value) => Math.round((Math.log(value / option.min) / ratio) * SLIDER_STEPS),
      fromSlider: (step) => option.min * Math.exp((step / SLIDER_STEPS) * ratio),
    };
  }
  const span = option.max - option.min;
  return {
    toSlider: (value) => Math.round(((value - option.min) / span) * SLIDER_STEPS),
    fromSlider: (step) => option.min + (step / SLIDER_STEPS) * span,
  };
}

// A value as the URL writes it: short, and read back by the checker.
function urlText(option, value) {
  if (option.kind === 'number') {
    return String(Number(value.toPrecision(URL_DIGITS)));
  }
  return String(value);
}

export class OptionsPanel {
  // `apply(search)` takes the URL query the panel wants and returns the
  // message that refuses it, or null once it is in force.
  constructor(site, values, apply) {
    this.site = site;
    this.apply = apply;
    this.values = { ...values };
    this.controls = {};
    this.element = document.createElement('form');
    this.element.id = 'panel';
    this.element.hidden = true;
    this.element.addEventListener('submit', (event) => event.preventDefault());
    const title = document.createElement('div');
    title.className = 'title';
    title.textContent = 'Options';
    const reset = this.button('Reset', () => this.reset());
    const close = this.button('Close (P)', () => this.toggle());
    title.append(reset, close);
    this.element.append(title);
    for (const option of site.options.filter(pageReads)) {
      this.element.append(this.row(option));
    }
    this.error = document.createElement('div');
    this.error.className = 'error';
    this.error.hidden = true;
    this.element.append(this.error);
    const opener = this.button('Options (P)', () => this.toggle());
    opener.id = 'panel-opener';
    document.body.append(this.element, opener);
  }

  button(label, action) {
    const button = document.createElement('button');
    button.type = 'button';
    button.textContent = label;
    button.addEventListener('click', action);
    return button;
  }

  toggle() {
    this.element.hidden = !this.element.hidden;
  }

  showError(message) {
    this.error.textContent = message || '';
    this.error.hidden = !message;
  }

  // One labelled control, its help as the tooltip.
  row(option) {
    const row = document.createElement('label');
    row.title = `${option.help}. Allowed: ${option.allowed}; default ${formatDefault(option)}.`;
    const name = document.createElement('span');
    name.textContent = option.key;
    row.append(name);
    let show;
    if (option.kind === 'boolean') {
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.addEventListener('change', () => this.change(option, box.checked));
      show = (value) => { box.checked = value; };
      row.append(box);
    } else if (option.kind === 'choice') {
      const select = document.createElement('select');
      for (const choice of option.choices) {
        select.append(new Option(choice, choice));
      }
      select.addEventListener('change', () => this.change(option, select.value));
      show = (value) => { select.value = value; };
      row.append(select);
    } else {
      const integer = option.kind === 'integer';
      const scale = integer
        ? { toSlider: (value) => value, fromSlider: (step) => step }
        : sliderScale(option);
      const slider = document.createElement('input');
      slider.type = 'range';
      slider.min = integer ? option.min : 0;
      slider.max = integer ? option.max : SLIDER_STEPS;
      const field = document.createElement('input');
      field.type = 'number';
      field.min = option.min;
      field.max = option.max;
      field.step = integer ? 1 : 'any';
      slider.addEventListener('input', () => {
        const value = scale.fromSlider(Number(slider.value));
        this.change(option, integer ? value : Number(value.toPrecision(URL_DIGITS)));
      });
      field.addEventListener('change', () => {
        if (field.value !== '') {
          this.change(option, Number(field.value));
        }
      });
      show = (value) => {
        slider.value = scale.toSlider(value);
        field.value = integer ? value : Number(value.toPrecision(URL_DIGITS + 2));
      };
      row.append(slider, field);
    }
    this.controls[option.key] = show;
    show(this.values[option.key]);
    return row;
  }

  // Puts `key = value` into the URL's query if the check takes it.
  change(option, value) {
    const params = new URLSearchParams(location.search);
    if (value === option.default) {
      params.delete(option.key);
    } else {
      params.set(option.key, urlText(option, value));
    }
    const refusal = this.apply(params.toString());
    if (refusal) {
      this.showError(refusal);
      this.controls[option.key](this.values[option.key]);
      return;
    }
    this.showError(null);
    this.values[option.key] = value;
  }

  // Every option the panel shows back at its default.
  reset() {
    const params = new URLSearchParams(location.search);
    for (const option of this.site.options.filter(pageReads)) {
      params.delete(option.key);
    }
    const refusal = this.apply(params.toString());
    this.showError(refusal);
    if (!refusal) {
      for (const option of this.site.options.filter(pageReads)) {
        this.values[option.key] = option.default;
        this.controls[option.key](option.default);
      }
    }
  }
}

function formatDefault(option) {
  return option.kind === 'number' ? formatNumber(option.default) : String(option.default);
}
