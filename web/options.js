// The page's URL read as the command line reads `--set`, `--time` and
// `--mouse`: each option checked against the option table that site.json
// carries (written out from src/config/options.rs), and a refusal worded as
// `spheres render --set` words it. So the page needs no server to check its
// options and runs from any static host.
//
// This is the page's side of one check whose Rust side is src/web/query.rs
// (with src/config/parse.rs and src/config/frame_values.rs); the browser
// test runs both on the same generated queries, so the two cannot drift.
// What they share is stated once, in the table: kinds, ranges, the words
// for what is allowed, defaults, who reads each key. What is written twice
// is only the grammar and the wording of the refusals.
//
// An argument's value is one TOML scalar on one line (a boolean, an
// integer, a float, a string, optionally followed by a # comment) or a bare
// word, which is the string it names.

// What pageState returns for a query the page refuses.
class PageError extends Error {}

// The largest and smallest TOML integer: a 64-bit signed one.
const I64_MAX = (1n << 63n) - 1n;
const I64_MIN = -(1n << 63n);

// Rust's str::trim: Unicode's White_Space, which differs from
// JavaScript's trim in U+0085 (Rust's) and U+FEFF (JavaScript's).
const RUST_WHITESPACE = '[\\t\\n\\v\\f\\r \\u0085\\u00a0\\u1680\\u2000-\\u200a\\u2028\\u2029\\u202f\\u205f\\u3000]';
const RUST_TRIM = new RegExp(`^${RUST_WHITESPACE}+|${RUST_WHITESPACE}+$`, 'g');

function rustTrim(text) {
  return text.replace(RUST_TRIM, '');
}

// Rust's `{}` of a finite f64: the shortest digits that read back as the
// same value, never with an exponent.
function rustPlain(number) {
  if (number === 0) {
    return Object.is(number, -0) ? '-0' : '0';
  }
  const sign = number < 0 ? '-' : '';
  const [mantissa, exponentText] = Math.abs(number).toExponential().split('e');
  const digits = mantissa.replace('.', '');
  const exponent = Number(exponentText);
  if (exponent >= digits.length - 1) {
    return sign + digits + '0'.repeat(exponent - digits.length + 1);
  }
  if (exponent >= 0) {
    return `${sign}${digits.slice(0, exponent + 1)}.${digits.slice(exponent + 1)}`;
  }
  return `${sign}0.${'0'.repeat(-exponent - 1)}${digits}`;
}

// config::format_number: Rust's text, always with a decimal point.
export function formatNumber(number) {
  const text = rustPlain(number);
  return text.includes('.') ? text : `${text}.0`;
}

// A float as messages show it: as TOML writes it.
function shownFloat(number, negative) {
  if (Number.isNaN(number)) {
    return negative ? '-nan' : 'nan';
  }
  if (!Number.isFinite(number)) {
    return number < 0 ? '-inf' : 'inf';
  }
  return Number.isInteger(number) ? `${rustPlain(number)}.0` : rustPlain(number);
}

// A parsed value as messages show it (parse.rs's shown_value).
function shownValue(value) {
  switch (value.type) {
    case 'string': {
      let shown = '"';
      for (const c of value.value) {
        const code = c.codePointAt(0);
        if (c === '"' || c === '\\') {
          shown += `\\${c}`;
        } else if (code < 0x20 || code === 0x7f) {
          shown += `\\u${code.toString(16).toUpperCase().padStart(4, '0')}`;
        } else {
          shown += c;
        }
      }
      return `${shown}"`;
    }
    case 'float':
      return shownFloat(value.value, value.negative);
    default:
      return String(value.value);
  }
}

// TOML's characters that a string may hold unescaped (literal strings:
// also the backslash and the double quote; neither: the single quote).
const BASIC_CHAR = /[\t\x20\x21\x23-\x5b\x5d-\x7e\u0080-\u{10ffff}]/u;
const LITERAL_CHAR = /[\t\x20-\x26\x28-\x7e\u0080-\u{10ffff}]/u;
const SIMPLE_ESCAPES = { b: '\b', t: '\t', n: '\n', f: '\f', r: '\r', e: '\x1b', '"': '"', '\\': '\\' };
const HEX_ESCAPE_DIGITS = { x: 2, u: 4, U: 8 };

// A TOML string at the start of `text`: [length, value], or null.
function matchString(text) {
  const quote = text[0];
  if (quote !== '"' && quote !== "'") {
    return null;
  }
  const multiline = text.startsWith(quote.repeat(3));
  const opening = multiline ? 3 : 1;
  const chars = Array.from(text.slice(opening));
  let value = '';
  let length = opening;
  for (let index = 0; index < chars.length; index += 1) {
    const c = chars[index];
    if (c === quote) {
      if (!multiline) {
        return [length + 1, value];
      }
      // A multi-line string ends at three quotes; up to two more before
      // them belong to the string.
      let run = 0;
      while (chars[index + run] === quote) {
        run += 1;
      }
      if (run >= 3) {
        if (run > 5) {
          return null;
        }
        return [length + run, value + quote.repeat(run - 3)];
      }
      value += quote.repeat(run);
      length += run;
      index += run - 1;
      continue;
    }
    if (quote === '"' && c === '\\') {
      const kind = chars[index + 1];
      if (kind in SIMPLE_ESCAPES) {
        value += SIMPLE_ESCAPES[kind];
        index += 1;
        length += 2;
        continue;
      }
      const digits = HEX_ESCAPE_DIGITS[kind];
      const hex = digits ? chars.slice(index + 2, index + 2 + digits).join('') : '';
      if (!digits || !new RegExp(`^[0-9A-Fa-f]{${digits}}$`).test(hex)) {
        return null;
      }
      const code = parseInt(hex, 16);
      if (code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) {
        return null;
      }
      value += String.fromCodePoint(code);
      index += 1 + digits;
      length += 2 + digits;
      continue;
    }
    if (!(quote === '"' ? BASIC_CHAR : LITERAL_CHAR).test(c)) {
      return null;
    }
    value += c;
    length += c.length;
  }
  return null;
}

// A TOML boolean, integer or float written as `word`, or null.
function scalarOfWord(word) {
  if (word === 'true' || word === 'false') {
    return { type: 'boolean', value: word === 'true' };
  }
  const integer = /^[+-]?(0|[1-9](_?[0-9])*)$/.test(word)
    || /^0x[0-9A-Fa-f](_?[0-9A-Fa-f])*$/.test(word)
    || /^0o[0-7](_?[0-7])*$/.test(word)
    || /^0b[01](_?[01])*$/.test(word);
  if (integer) {
    const digits = word.replaceAll('_', '');
    const negative = digits.startsWith('-');
    const magnitude = BigInt(digits.replace(/^[+-]/, ''));
    const value = negative ? -magnitude : magnitude;
    return value > I64_MAX || value < I64_MIN ? null : { type: 'integer', value };
  }
  const float = /^[+-]?(0|[1-9](_?[0-9])*)(\.[0-9](_?[0-9])*)?([eE][+-]?[0-9](_?[0-9])*)?$/.test(word)
    && /[.eE]/.test(word);
  if (float) {
    // TOML refuses a float too large for an f64.
    const value = Number(word.replaceAll('_', ''));
    return Number.isFinite(value) ? { type: 'float', value } : null;
  }
  const special = /^([+-]?)(inf|nan)$/.exec(word);
  if (special) {
    const negative = special[1] === '-';
    const value = special[2] === 'nan' ? NaN : (negative ? -Infinity : Infinity);
    return { type: 'float', value, negative };
  }
  return null;
}

// The value of a KEY=VALUE argument (parse.rs's parse_argument_value), or
// null when it is none.
function parseArgumentValue(text) {
  if (/[\n\r]/.test(text)) {
    return null;
  }
  let scalar = null;
  let length = 0;
  const string = matchString(text);
  if (string) {
    [length, scalar] = [string[0], { type: 'string', value: string[1] }];
  } else if (!['"', "'"].includes(text[0])) {
    // TOML reads a value up to the first of these.
    const word = /^[^=,[\]{} \t#\r\n]*/u.exec(text)[0];
    [length, scalar] = [word.length, word ? scalarOfWord(word) : null];
  }
  const rest = text.slice(length);
  if (scalar && /^[ \t]*(#[^\x00-\x08\x0a-\x1f\x7f]*)?$/.test(rest)) {
    return scalar;
  }
  const bareWord = /^[A-Za-z_]+$/.test(text) && !['true', 'false', 'inf', 'nan'].includes(text);
  return bareWord ? { type: 'string', value: text } : null;
}

// Levenshtein distance, for the "did you mean" hint.
function editDistance(a, b) {
  const left = Array.from(a);
  const right = Array.from(b);
  let previous = right.map((_, index) => index).concat(right.length);
  left.forEach((ca, i) => {
    const current = [i + 1];
    right.forEach((cb, j) => {
      current.push(Math.min(previous[j] + (ca === cb ? 0 : 1), previous[j + 1] + 1, current[j] + 1));
    });
    previous = current;
  });
  return previous[right.length];
}

function unknownKeyMessage(site, key) {
  const known = site.options.map((option) => option.key);
  const upper = key.toUpperCase();
  let closest = null;
  for (const candidate of known) {
    const distance = editDistance(upper, candidate);
    if (!closest || distance < closest[0] || (distance === closest[0] && candidate < closest[1])) {
      closest = [distance, candidate];
    }
  }
  const hint = closest && closest[0] <= 3 ? `did you mean ${closest[1]}? ` : '';
  return `unknown key \`${key}\`: ${hint}known keys are ${known.join(', ')}`;
}

// A value checked against its option's kind and range (parse.rs's
// check_value): the option's value, or a PageError's message thrown.
function checkValue(option, value) {
  const { key, allowed } = option;
  const shown = shownValue(value);
  const outOfRange = () => { throw `${key} = ${shown} is out of range: allowed is ${allowed}`; };
  if (option.kind === 'boolean' && value.type === 'boolean') {
    return value.value;
  }
  if (option.kind === 'integer' && value.type === 'integer') {
    if (value.value < BigInt(option.min) || value.value > BigInt(option.max)) {
      outOfRange();
    }
    return Number(value.value);
  }
  if (option.kind === 'number' && (value.type === 'integer' || value.type === 'float')) {
    const number = Number(value.value);
    if (!Number.isFinite(number) || number < option.min || number > option.max) {
      outOfRange();
    }
    return number;
  }
  if (option.kind === 'choice' && value.type === 'string') {
    if (!option.choices.includes(value.value)) {
      throw `${key} = ${shown} is not one of the choices: allowed is ${allowed}`;
    }
    return value.value;
  }
  throw `${key} = ${shown} has the wrong type (${value.type}): ${key} takes ${allowed}`;
}

// The text of an option's value, as in the config file.
export function valueText(option, value) {
  switch (option.kind) {
    case 'number':
      return formatNumber(value);
    case 'choice':
      return `"${value}"`;
    default:
      return String(value);
  }
}

// Options assembled from the defaults and the URL's parameters,
// remembering where each came from (parse.rs's ConfigBuilder).
class OptionsBuilder {
  constructor(site) {
    this.site = site;
    this.values = Object.fromEntries(site.options.map((option) => [option.key, option.default]));
    this.origins = {};
  }

  applyUrlParameter(key, value) {
    const argument = `${key}=${value}`;
    const location = `URL parameter ${argument}`;
    const split = argument.indexOf('=');
    const name = rustTrim(argument.slice(0, split));
    const valueText = rustTrim(argument.slice(split + 1));
    const option = this.site.options.find((candidate) => candidate.key === name);
    if (!option) {
      throw new PageError(`${location}: ${unknownKeyMessage(this.site, name)}`);
    }
    const parsed = parseArgumentValue(valueText);
    if (!parsed) {
      throw new PageError(`${location}: cannot read \`${valueText}\` as a value for ${name}: write ${option.allowed}`);
    }
    try {
      this.values[name] = checkValue(option, parsed);
    } catch (message) {
      throw new PageError(`${location}: ${message}`);
    }
    this.origins[name] = location;
  }

  // What only the keys together decide: the field of view's swing.
  finish() {
    const [lowest, highest] = this.site.fovLimits;
    const start = this.values.START_FOV;
    const variance = this.values.VARIANCE_FOV;
    const narrowest = start - variance;
    const widest = start + variance;
    if (narrowest < lowest || widest > highest) {
      const startOrigin = this.origins.START_FOV || 'default';
      const varianceOrigin = this.origins.VARIANCE_FOV || 'default';
      const location = this.origins.VARIANCE_FOV || !this.origins.START_FOV ? varianceOrigin : startOrigin;
      throw new PageError(`${location}: START_FOV = ${formatNumber(start)} (${startOrigin}) with VARIANCE_FOV = ` +
        `${formatNumber(variance)} (${varianceOrigin}) lets the field of view swing from ${formatNumber(narrowest)}° ` +
        `to ${formatNumber(widest)}°; START_FOV − VARIANCE_FOV and START_FOV + VARIANCE_FOV must both lie within ` +
        `${rustPlain(lowest)} to ${rustPlain(highest)} degrees`);
    }
    return this.values;
  }
}

// Rust's parse::<f64>: an optional sign, digits with an optional point (or
// a point and digits), an optional exponent; or inf, infinity, nan.
function rustParseFloat(text) {
  if (/^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(text)) {
    return Number(text);
  }
  return /^[+-]?(inf|infinity|nan)$/i.test(text) ? NaN : null;
}

function parseTime(text) {
  const time = rustParseFloat(rustTrim(text));
  if (time === null || !Number.isFinite(time)) {
    throw new PageError(`time: \`${text}\` is not a time: write seconds as a number, for example 12.5`);
  }
  return time;
}

function parseMouse(text) {
  const bad = () => new PageError(`mouse: \`${text}\` is not a mouse position: write X,Y (or X,Y,Z,W) in pixels, ` +
    'for example 300,200');
  const values = text.split(',').map((part) => {
    const value = rustParseFloat(rustTrim(part));
    if (value === null) {
      throw bad();
    }
    return Math.fround(value);
  });
  if (values.some((value) => !Number.isFinite(value)) || (values.length !== 2 && values.length !== 4)) {
    throw bad();
  }
  return values.length === 2 ? [...values, 0, 0] : values;
}

// What the page draws from for the URL query `search` (src/web/query.rs's
// PageSettings::page_state), or { error } with the message `--set` gives.
export function pageState(site, search) {
  try {
    return checkedState(site, search);
  } catch (error) {
    if (error instanceof PageError) {
      return { error: error.message };
    }
    throw error;
  }
}

function checkedState(site, search) {
  const builder = new OptionsBuilder(site);
  let time = null;
  let mouse = null;
  let present = 'canvas';
  for (const [key, value] of new URLSearchParams(search)) {
    if (key === 'time') {
      time = parseTime(value);
    } else if (key === 'mouse') {
      mouse = parseMouse(value);
    } else if (key === 'present') {
      if (value !== 'canvas' && value !== 'copy') {
        throw new PageError(`present: \`${value}\` is not a way to show frames: write canvas (the default) or copy`);
      }
      present = value;
    } else if (!key.startsWith(site.trackerParameters.prefix) && !site.trackerParameters.keys.includes(key)) {
      // Not a link tracker's parameter (utm_source, fbclid, …), which is passed over.
      builder.applyUrlParameter(key, value);
    }
  }
  const values = builder.finish();
  // Values the page cannot draw, with why.
  for (const [key, refused] of Object.entries(site.decisions.refusals)) {
    if (Object.hasOwn(refused, values[key])) {
      throw new PageError(refused[values[key]]);
    }
  }
  // The pipeline constants: each `reaches: Constant` key under its own
  // name, a boolean or a choice as the number site.json gives its value,
  // then the internal ones.
  const constants = {};
  for (const option of site.options.filter((candidate) => candidate.reach === 'constant')) {
    const value = values[option.key];
    constants[option.key] = option.constantValues ? option.constantValues[String(value)] : value;
  }
  Object.assign(constants, site.internalConstants);
  // The live block: one f32 for each `reaches: Uniform` key, in table order.
  const live = new Float32Array(site.interface.uniforms.optionsBytes / 4);
  site.options.filter((option) => option.reach === 'uniform').forEach((option, index) => {
    live[index] = values[option.key];
  });
  // The tracer, as the native plan chooses it for these values.
  const tracer = site.decisions.tracer;
  return {
    constants,
    live: Array.from(live),
    tracer: tracer.byValues[JSON.stringify(tracer.keys.map((key) => values[key]))],
    time,
    mouse,
    mouseMode: values.MOUSE_MODE,
    present,
    options: site.options.map((option) => `${option.key}=${valueText(option, values[option.key])}`).join(' '),
    values,
  };
}
