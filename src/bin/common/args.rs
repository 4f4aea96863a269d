#![allow(dead_code)] // each tool uses only some of these
//! Command-line arguments of the small tools in src/bin (no dependency: a few flags each).
//! `--help`/`-h` prints the usage and exits 0 without doing anything else; an unknown
//! `--flag`, a missing option value or a surplus positional argument is an error (exit 2).

use std::collections::HashMap;

pub struct Args {
    pub usage: &'static str,
    pub positional: Vec<String>,
    flags: Vec<String>,
    values: HashMap<String, String>,
}

/// `flags`: options without a value (`--quick`); `options`: options with one (`--stop 300`);
/// at most `max_positional` other arguments.
pub fn parse(usage: &'static str, flags: &[&str], options: &[&str], max_positional: usize) -> Args {
    let mut a = Args { usage, positional: Vec::new(), flags: Vec::new(), values: HashMap::new() };
    let mut it = std::env::args().skip(1);
    while let Some(s) = it.next() {
        if s == "--help" || s == "-h" {
            println!("{}", usage);
            std::process::exit(0);
        } else if flags.contains(&s.as_str()) {
            a.flags.push(s);
        } else if options.contains(&s.as_str()) {
            match it.next() {
                Some(v) => {
                    a.values.insert(s, v);
                }
                None => a.fail(&format!("{} needs a value", s)),
            }
        } else if s.starts_with('-') && s.len() > 1 && s.parse::<f64>().is_err() {
            a.fail(&format!("unknown option {}", s));
        } else if a.positional.len() < max_positional {
            a.positional.push(s);
        } else {
            a.fail(&format!("unexpected argument {}", s));
        }
    }
    a
}

impl Args {
    pub fn fail(&self, msg: &str) -> ! {
        eprintln!("error: {}\n{}", msg, self.usage);
        std::process::exit(2);
    }
    pub fn flag(&self, name: &str) -> bool {
        self.flags.iter().any(|f| f == name)
    }
    pub fn value(&self, name: &str) -> Option<&str> {
        self.values.get(name).map(|s| s.as_str())
    }
    /// A number option, `default` when absent; an unparsable value is an error.
    pub fn num(&self, name: &str, default: f64) -> f64 {
        match self.value(name) {
            None => default,
            Some(s) => s.parse().unwrap_or_else(|_| self.fail(&format!("{} {}: not a number", name, s))),
        }
    }
    /// The i-th positional argument as a number (required).
    pub fn pos_num(&self, i: usize, what: &str) -> f64 {
        let s = self.positional.get(i).unwrap_or_else(|| self.fail(&format!("missing {}", what)));
        s.parse().unwrap_or_else(|_| self.fail(&format!("{} {}: not a number", what, s)))
    }
    pub fn pos(&self, i: usize, what: &str) -> &str {
        self.positional.get(i).map(|s| s.as_str()).unwrap_or_else(|| self.fail(&format!("missing {}", what)))
    }
}
