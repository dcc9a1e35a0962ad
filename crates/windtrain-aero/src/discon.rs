//! Reader of ROSCO's `DISCON.IN` controller parameter file (ROSCO 2.x layout): every line
//! `value [value ...]  ! Name  - description`; section headers and comments start with `!`.
//! The reader keeps every entry with its line number; [`crate::control::RoscoParams`] takes the
//! gains and limits of the modes windtrain supports and rejects the others, naming the entry.

use std::collections::HashMap;
use std::path::Path;

use crate::AeroError;

/// The NREL 5 MW `DISCON.IN` shipped with the rosco 2.10.6 wheel (`data/turbines/nrel5mw/`).
pub const NREL5MW_DISCON: &str = include_str!("../../../data/turbines/nrel5mw/DISCON.IN");

/// The entries of one `DISCON.IN` file.
#[derive(Debug, Clone, PartialEq)]
pub struct Discon {
    /// File name used in messages.
    pub file: String,
    /// Entry name -> (1-based line, raw value text).
    entries: HashMap<String, (usize, String)>,
}

impl Discon {
    /// Parse the text of a `DISCON.IN` file (`file` names it in messages).
    pub fn parse(text: &str, file: &str) -> Result<Discon, AeroError> {
        let mut entries = HashMap::new();
        for (i, line) in text.lines().enumerate() {
            let t = line.trim();
            if t.is_empty() || t.starts_with('!') {
                continue;
            }
            let Some((value, rest)) = t.split_once('!') else {
                continue;
            };
            let Some(name) = rest.split_whitespace().next() else {
                return Err(AeroError::parse(
                    file,
                    i + 1,
                    "entry without a name after `!`",
                ));
            };
            // ROSCO reads the file line by line, so a repeated name is a mistake (an edited copy
            // left behind); taking either copy silently would run another controller.
            if let Some((first, _)) = entries.get(name) {
                return Err(AeroError::parse(
                    file,
                    i + 1,
                    format!(
                        "entry `{name}` given twice: on line {first} and on line {}",
                        i + 1
                    ),
                ));
            }
            entries.insert(name.to_string(), (i + 1, value.trim().to_string()));
        }
        if entries.is_empty() {
            return Err(AeroError::parse(file, 0, "no `value ! Name` entries found"));
        }
        Ok(Discon {
            file: file.to_string(),
            entries,
        })
    }

    /// Read and parse a file from disk (a regular file only; UTF-8 or Latin-1 text).
    pub fn read(path: &Path) -> Result<Discon, AeroError> {
        let text = windtrain_core::fsio::read_text(path).map_err(|e| AeroError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Discon::parse(&text, &path.display().to_string())
    }

    /// The NREL 5 MW file shipped with windtrain.
    pub fn nrel5mw() -> Result<Discon, AeroError> {
        Discon::parse(NREL5MW_DISCON, "data/turbines/nrel5mw/DISCON.IN")
    }

    /// Line number of `name` (0 when absent).
    pub fn line(&self, name: &str) -> usize {
        self.entries.get(name).map_or(0, |e| e.0)
    }

    /// All numbers of entry `name`.
    pub fn numbers(&self, name: &str) -> Result<Vec<f64>, AeroError> {
        let (line, raw) = self
            .entries
            .get(name)
            .ok_or_else(|| AeroError::parse(&self.file, 0, format!("entry `{name}` missing")))?;
        raw.split_whitespace()
            .map(|w| {
                w.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        AeroError::parse(
                            &self.file,
                            *line,
                            format!("entry `{name}`: `{w}` is not a finite number"),
                        )
                    })
            })
            .collect()
    }

    /// The single number of entry `name`.
    pub fn number(&self, name: &str) -> Result<f64, AeroError> {
        let v = self.numbers(name)?;
        match v.as_slice() {
            [x] => Ok(*x),
            _ => Err(AeroError::parse(
                &self.file,
                self.line(name),
                format!("entry `{name}`: expected one number, found {}", v.len()),
            )),
        }
    }

    /// Entry `name` as an integer mode flag (0 when the entry is absent).
    pub fn mode(&self, name: &str) -> Result<i64, AeroError> {
        if !self.entries.contains_key(name) {
            return Ok(0);
        }
        let x = self.number(name)?;
        if x.fract() != 0.0 {
            return Err(AeroError::parse(
                &self.file,
                self.line(name),
                format!("entry `{name}` = {x} must be an integer mode"),
            ));
        }
        Ok(x as i64)
    }

    /// `n` numbers of entry `name`, the count given by entry `count` (checked).
    pub fn table(&self, name: &str, count: &str) -> Result<Vec<f64>, AeroError> {
        let n = self.mode(count)?;
        let v = self.numbers(name)?;
        if n < 1 || v.len() != n as usize {
            return Err(AeroError::parse(
                &self.file,
                self.line(name),
                format!(
                    "entry `{name}` has {} values but `{count}` = {n}; they must agree and be >= 1",
                    v.len()
                ),
            ));
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nrel5mw_file_reads() {
        let d = Discon::nrel5mw().unwrap();
        assert_eq!(d.mode("VS_ControlMode").unwrap(), 2);
        assert_eq!(d.number("WE_GearboxRatio").unwrap(), 97.0);
        assert_eq!(d.table("PC_GS_KP", "PC_GS_n").unwrap().len(), 30);
    }

    #[test]
    fn errors_name_entry_and_line() {
        let d = Discon::parse(
            "!x\n1.5   ! VS_ControlMode - mode\nabc ! VS_RtPwr - p\n",
            "f",
        )
        .unwrap();
        let e = d.mode("VS_ControlMode").unwrap_err().to_string();
        assert!(e.contains("f:2") && e.contains("VS_ControlMode"), "{e}");
        let e = d.number("VS_RtPwr").unwrap_err().to_string();
        assert!(e.contains("f:3") && e.contains("abc"), "{e}");
        let e = Discon::parse("1 ! VS_RtPwr\n! c\n2 ! VS_RtPwr - copy\n", "dup.IN")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("dup.IN:3:") && e.contains("line 1") && e.contains("line 3"),
            "{e}"
        );
        assert!(
            d.number("PC_RefSpd")
                .unwrap_err()
                .to_string()
                .contains("missing")
        );
    }
}
