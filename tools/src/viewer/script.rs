//! Scripted input for `ssgi view --script FILE`: the tests' and docs/viewer.md's
//! pictures' way to drive the window. One command a line, `#` starts a comment:
//!
//! ```text
//! key m            # a key, by the name the key table gives (m, 3, Tab, F2, ...)
//! key Tab shift    # ... with Shift
//! orbit 30 -10     # degrees about the vertical, then up
//! zoom 0.8         # distance factor
//! pan 0.1 0        # right and up, in units of the distance
//! resize 640x480   # the window's inner size; the next step waits for it
//! wait 5           # frames
//! screenshot NAME  # NAME/ in --out: the files of ssgi render, and screen.png
//! print            # the configuration, as the `c` key prints it
//! ```
//! After the last line the viewer renders one more frame and exits.

use crate::Error;
use std::path::Path;

#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    Key { name: String, shift: bool },
    Orbit { yaw: f32, pitch: f32 },
    Zoom(f32),
    Pan { right: f32, up: f32 },
    Resize(u32, u32),
    Wait(u32),
    Screenshot(String),
    Print,
}

/// The steps of a script file, each with its line number.
pub fn load(path: &Path) -> Result<Vec<(usize, Step)>, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    parse(&text).map_err(|(line, message)| Error::Script { path: path.to_path_buf(), line, message })
}

/// The steps of a script; an error is (line, what is wrong).
pub fn parse(text: &str) -> Result<Vec<(usize, Step)>, (usize, String)> {
    let mut steps = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let words: Vec<&str> = line.split_whitespace().collect();
        let step = parse_step(&words).map_err(|m| (i + 1, m))?;
        steps.push((i + 1, step));
    }
    Ok(steps)
}

fn parse_step(words: &[&str]) -> Result<Step, String> {
    let number = |k: usize| -> Result<f32, String> {
        let w = words.get(k).ok_or_else(|| format!("`{}` needs {k} number(s)", words[0]))?;
        w.parse::<f32>().ok().filter(|v| v.is_finite()).ok_or_else(|| format!("`{w}` is not a finite number"))
    };
    let arity = |n: usize| -> Result<(), String> {
        if words.len() == n + 1 {
            Ok(())
        } else {
            Err(format!("`{}` takes {n} argument(s), got {}", words[0], words.len() - 1))
        }
    };
    Ok(match words[0] {
        "key" => {
            let name = words.get(1).ok_or("`key` needs a key name (see the key table)")?;
            let shift = match words.get(2) {
                None => false,
                Some(&"shift") => true,
                Some(other) => return Err(format!("`{other}`: the only key modifier is `shift`")),
            };
            if super::controls::Action::for_key(name, shift).is_none() {
                return Err(format!("unknown key `{name}` (see the key table in docs/viewer.md)"));
            }
            Step::Key { name: name.to_string(), shift }
        }
        "orbit" => {
            arity(2)?;
            Step::Orbit { yaw: number(1)?, pitch: number(2)? }
        }
        "zoom" => {
            arity(1)?;
            let f = number(1)?;
            if f <= 0.0 {
                return Err(format!("zoom factor {f}: must be above 0"));
            }
            Step::Zoom(f)
        }
        "pan" => {
            arity(2)?;
            Step::Pan { right: number(1)?, up: number(2)? }
        }
        "resize" => {
            arity(1)?;
            let (w, h) = ssgi::config::parse_size(words[1])?;
            if w == 0 || h == 0 {
                return Err(format!("resize {w}x{h}: both sides must be at least 1"));
            }
            Step::Resize(w, h)
        }
        "wait" => {
            arity(1)?;
            Step::Wait(words[1].parse().map_err(|_| format!("`{}`: expected a frame count", words[1]))?)
        }
        "screenshot" => {
            arity(1)?;
            let name = words[1];
            if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') {
                return Err(format!("screenshot name `{name}`: letters, digits, - and _ only (it names a folder)"));
            }
            Step::Screenshot(name.to_string())
        }
        "print" => {
            arity(0)?;
            Step::Print
        }
        other => {
            return Err(format!(
                "unknown command `{other}`: expected key, orbit, zoom, pan, resize, wait, screenshot or print"
            ))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_command_and_names_the_bad_line() {
        let text = "# comment\nkey m\nkey Tab shift\norbit 30 -10\nzoom 0.5 # closer\npan 0.1 0\nresize 640x480\nwait 3\nscreenshot a-1\nprint\n";
        let steps = match parse(text) {
            Ok(s) => s,
            Err(e) => panic!("{e:?}"),
        };
        assert_eq!(steps.len(), 9);
        assert_eq!(steps[0], (2, Step::Key { name: "m".into(), shift: false }));
        assert_eq!(steps[5].1, Step::Resize(640, 480));
        assert_eq!(parse("wait 1\nkey x").err().map(|e| e.0), Some(2));
        assert_eq!(parse("zoom -1").err().map(|e| e.0), Some(1));
        assert_eq!(parse("orbit 1").err().map(|e| e.0), Some(1));
        assert_eq!(parse("orbit nan 2").err().map(|e| e.0), Some(1));
        assert_eq!(parse("screenshot ../x").err().map(|e| e.0), Some(1));
        assert_eq!(parse("resize 0x10").err().map(|e| e.0), Some(1));
        assert_eq!(parse("fly 1").err().map(|e| e.0), Some(1));
    }
}
