//! The carrier-torque CSV, an input format next to the OpenFAST readers ([`crate::openfast_out`]):
//! two columns, time in s and carrier torque in N m, separated by commas, semicolons, tabs or
//! spaces; a first line that is not two numbers is a header, `#` starts a comment line, a value
//! may be quoted. What `windtrain gear simulate --torque FILE` reads; every front end reads it
//! here.

use std::path::Path;

use windtrain_gear::TorqueSeries;

use crate::error::StudyError;

/// Read the torque CSV at `path` (through `windtrain_core::fsio`, so a FIFO or a device is
/// refused) and check it ([`parse`]); errors name the file (and the line).
pub fn read(path: &Path) -> Result<TorqueSeries, StudyError> {
    let text = windtrain_core::fsio::read_text(path)
        .map_err(|e| StudyError::Data(format!("cannot read {}: {e}", path.display())))?;
    parse(&text, &path.display().to_string())
}

/// The series of a torque CSV's text (see the module doc): times finite and strictly increasing,
/// torques finite, at least one row. `name` names the file in the error, with the 1-based line.
/// A row of three or more columns is refused (a decimal comma, `0,1,300000`, would be misread).
pub fn parse(text: &str, name: &str) -> Result<TorqueSeries, StudyError> {
    let mut time_s = Vec::new();
    let mut torque_n_m = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = line
            .split([',', ';', '\t', ' '])
            .map(|c| c.trim_matches(['"', '\'']))
            .filter(|c| !c.is_empty())
            .collect();
        let parsed: Option<(f64, f64)> = match cols.as_slice() {
            [a, b] => a.parse().ok().zip(b.parse().ok()),
            [a, _, _, ..] if a.parse::<f64>().is_ok() => {
                return Err(StudyError::Data(format!(
                    "{name}:{}: {} columns, expected two (time in s, torque in N m; a decimal \
                     point, not a comma)",
                    i + 1,
                    cols.len()
                )));
            }
            _ => None,
        };
        match parsed {
            Some((t, q)) => {
                time_s.push(t);
                torque_n_m.push(q);
            }
            None if time_s.is_empty() && i == 0 => {} // header
            None => {
                return Err(StudyError::Data(format!(
                    "{name}:{}: expected two numbers (time in s, torque in N m), got `{line}`",
                    i + 1
                )));
            }
        }
    }
    let s = TorqueSeries { time_s, torque_n_m };
    s.check()
        .map_err(|e| StudyError::Data(format!("{name}: {e}")))?;
    Ok(s)
}

/// A series of more than one row must span the run `[0, duration_s]` (1 ms slack): outside its
/// times it would be extrapolated silently. `name` names the file in the error.
pub fn check_covers_run(s: &TorqueSeries, duration_s: f64, name: &str) -> Result<(), StudyError> {
    let (Some(&t0), Some(&t1)) = (s.time_s.first(), s.time_s.last()) else {
        return Ok(());
    };
    if s.time_s.len() > 1 && (t0 > 1e-3 || t1 < duration_s - 1e-3) {
        return Err(StudyError::Data(format!(
            "{name}: the torque series covers {t0} .. {t1} s but the run needs 0 .. {duration_s} s"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn header_comments_quotes_and_separators() {
        let s = parse(
            "time_s;torque_n_m\n# c\n0;\"1e6\"\n0.5\t2e6\n1 3e6\n",
            "f.csv",
        )
        .unwrap();
        assert_eq!(s.time_s, [0.0, 0.5, 1.0]);
        assert_eq!(s.torque_n_m, [1e6, 2e6, 3e6]);
    }

    #[test]
    fn errors_name_the_file_and_line() {
        let e = parse("t,q\n0,1,300000\n", "f.csv").unwrap_err().to_string();
        assert!(e.contains("f.csv:2") && e.contains("3 columns"), "{e}");
        let e = parse("0,1\nx,2\n", "f.csv").unwrap_err().to_string();
        assert!(
            e.contains("f.csv:2") && e.contains("expected two numbers"),
            "{e}"
        );
        let e = parse("1,2\n0,3\n", "f.csv").unwrap_err().to_string();
        assert!(e.contains("f.csv") && e.contains("increase"), "{e}");
        let e = parse("t,q\n", "f.csv").unwrap_err().to_string();
        assert!(e.contains("f.csv"), "{e}");
    }

    #[test]
    fn a_series_must_cover_the_run() {
        let s = parse("5,1\n6,1\n", "f.csv").unwrap();
        let e = check_covers_run(&s, 1.0, "f.csv").unwrap_err().to_string();
        assert!(e.contains("covers 5 .. 6 s"), "{e}");
        let s = parse("0,1\n1,1\n", "f.csv").unwrap();
        assert!(check_covers_run(&s, 1.0, "f.csv").is_ok());
        // A single row is a constant: it covers any run.
        assert!(check_covers_run(&parse("3,1\n", "f.csv").unwrap(), 1.0, "f.csv").is_ok());
    }
}
