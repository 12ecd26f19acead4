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

// A value as the URL writes it, which the checker reads back as the same
// value: JavaScript's shortest text of a number (1e-7 and 1e+21 are TOML
// floats too), a boolean's word, a choice's bare name.
function urlText(value) {
  return String(value);
}

// A dragged slider's number, to URL_DIGITS significant digits: no value a
// user picks by hand needs more, and the URL stays short.
function rounded(value) {
  return Number(value.toPrecision(URL_DIGITS));
}

export class OptionsPanel {
  // `search` is the URL query the options came from; `apply(search)` takes
  // the query the panel wants and returns the message that refuses it, or
  // null once it is in force.
  constructor(site, values, search, apply) {
    this.site = site;
    this.apply = apply;
    this.values = { ...values };
    this.search = search;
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
      // A live option follows the slider as it moves; one that builds
      // pipelines (DEPTH, WALL_RADIUS) changes when the slider is let go.
      slider.addEventListener(option.reach === 'uniform' ? 'input' : 'change', () => {
        const value = scale.fromSlider(Number(slider.value));
        this.change(option, integer ? value : rounded(value));
      });
      field.addEventListener('change', () => {
        if (field.value === '') {
          this.showError(`${option.key}: that is no number; write ${option.allowed}`);
          show(this.values[option.key]);
        } else {
          this.change(option, Number(field.value));
        }
      });
      show = (value) => {
        slider.value = scale.toSlider(value);
        field.value = value;
      };
      row.append(slider, field);
    }
    this.controls[option.key] = show;
    show(this.values[option.key]);
    return row;
  }

  // Puts `key = value` into the query if the check takes it; a refusal
  // shows its message and leaves the controls as they were.
  change(option, value) {
    const params = new URLSearchParams(this.search);
    if (value === option.default) {
      params.delete(option.key);
    } else {
      params.set(option.key, urlText(value));
    }
    this.propose(params, { [option.key]: value });
  }

  // Every option the panel shows back at its default.
  reset() {
    const params = new URLSearchParams(this.search);
    const defaults = {};
    for (const option of this.site.options.filter(pageReads)) {
      params.delete(option.key);
      defaults[option.key] = option.default;
    }
    this.propose(params, defaults);
  }

  propose(params, changed) {
    const search = params.toString();
    const refusal = this.apply(search);
    if (!refusal) {
      this.search = search;
      Object.assign(this.values, changed);
    }
    this.showError(refusal);
    for (const key of Object.keys(changed)) {
      this.controls[key](this.values[key]);
    }
  }

  // Back to `values` and `search` (a change the GPU refused), saying why.
  restore(values, search, message) {
    this.values = { ...values };
    this.search = search;
    for (const [key, show] of Object.entries(this.controls)) {
      show(this.values[key]);
    }
    this.showError(message);
  }
}

function formatDefault(option) {
  return option.kind === 'number' ? formatNumber(option.default) : String(option.default);
}
