//! A property test of config parsing: many thousands of generated inputs,
//! valid and broken, never panic, and every refusal names a key or a line.

use spheres::config::{ConfigBuilder, OPTION_SPECS};

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Random(u64);

impl Random {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len())]
    }
}

const VALUES: &[&str] = &[
    "true",
    "false",
    "0",
    "1",
    "3",
    "16",
    "17",
    "-1",
    "90",
    "90.0",
    "1e3",
    "1e300",
    "-0.0",
    "nan",
    "inf",
    "-inf",
    "0.05",
    "4.95",
    "179",
    "180",
    "\"robust\"",
    "\"textbook\"",
    "\"x\"",
    "''",
    "[1, 2]",
    "{ a = 1 }",
    "1979-05-27",
    "0x10",
    "1_000",
    "=",
    "",
    "\"unterminated",
    "[",
    "9999999999999999999999",
    "3.",
    ".5",
    "+5",
    "tru",
];
const JUNK: &[&str] = &[
    "[table]",
    "[[array]]",
    "# comment",
    "",
    "=",
    "KEY",
    "\"quoted key\" = 1",
    "a.b = 2",
    "\u{feff}",
    "\t",
    "DEPTH = 1 # ok",
];

fn generate(random: &mut Random) -> String {
    let keys: Vec<&str> =
        OPTION_SPECS.iter().map(|spec| spec.key).chain(["depth", "DEPHT", "FOV", "", "ünï"]).collect();
    let mut text = String::new();
    for _ in 0..random.below(6) {
        match random.below(4) {
            0 => text.push_str(random.pick(JUNK)),
            _ => {
                let key = random.pick(&keys);
                let value = random.pick(VALUES);
                text.push_str(&format!("{key} = {value}"));
            }
        }
        text.push_str(if random.below(8) == 0 { "\r\n" } else { "\n" });
    }
    text
}

#[test]
fn thousands_of_generated_configs_never_panic_and_every_error_says_where() {
    let mut random = Random(0x5eed_1234_abcd_ef01);
    let (mut accepted, mut refused) = (0, 0);
    for case in 0..20_000 {
        let text = generate(&mut random);
        let result = std::panic::catch_unwind(|| {
            let mut builder = ConfigBuilder::new();
            builder.apply_toml("fuzz.toml", &text).and_then(|()| builder.finish())
        });
        match result {
            Err(_) => panic!("case {case} panicked on {text:?}"),
            Ok(Ok(_)) => accepted += 1,
            Ok(Err(error)) => {
                refused += 1;
                // The location's line is a line of the input, and when a key
                // is blamed, that line is where the key stands.
                let location = error.location.to_string();
                let line_number = location
                    .strip_prefix("fuzz.toml:")
                    .and_then(|rest| rest.split(':').next())
                    .or_else(|| location.strip_prefix("fuzz.toml line "))
                    .and_then(|number| number.parse::<usize>().ok())
                    .unwrap_or_else(|| panic!("case {case}: no line in {location:?} for {text:?}"));
                let lines: Vec<&str> = text.lines().collect();
                assert!(
                    line_number >= 1 && line_number <= lines.len().max(1),
                    "case {case}: line {line_number} of {text:?}"
                );
                if let Some(key) = &error.key {
                    let line = lines.get(line_number - 1).copied().unwrap_or_default();
                    let blamed = if location.contains(" line ") { "START_FOV|VARIANCE_FOV" } else { key.as_str() };
                    assert!(
                        blamed.split('|').any(|name| line.contains(name)) || line.contains(&format!("[{key}")),
                        "case {case}: {error} points at line {line_number} {line:?}, which lacks {key}, in {text:?}"
                    );
                }
                assert!(!error.message.is_empty(), "case {case}: empty message for {text:?}");
            }
        }
    }
    // Both kinds were exercised in quantity.
    assert!(accepted > 1000 && refused > 1000, "accepted {accepted}, refused {refused}");
}

#[test]
fn generated_overrides_never_panic_and_quote_the_argument() {
    let mut random = Random(0xfeed_beef_0bad_cafe);
    let keys: Vec<&str> = OPTION_SPECS.iter().map(|spec| spec.key).chain(["", "X", "DEPTH "]).collect();
    for case in 0..20_000 {
        let argument = match random.below(5) {
            0 => random.pick(VALUES).to_string(),
            _ => format!("{}={}", random.pick(&keys), random.pick(VALUES)),
        };
        let result = std::panic::catch_unwind(|| ConfigBuilder::new().apply_override(&argument));
        match result {
            Err(_) => panic!("case {case} panicked on --set {argument:?}"),
            Ok(Ok(())) => {}
            Ok(Err(error)) => assert_eq!(error.location.to_string(), format!("--set {argument}"), "case {case}"),
        }
    }
}
