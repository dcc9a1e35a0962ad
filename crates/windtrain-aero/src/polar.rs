//! Airfoil polars: lift and drag coefficients tabulated against the angle of attack, looked up by
//! linear interpolation (the paper's eq. 37-38 need Cl(alpha) and Cd(alpha); the paper gives no
//! tables, see `docs/model.md`).
//!
//! A polar must cover -180..180 deg (so every inflow angle, including reversed flow, has a value),
//! with strictly increasing angles, finite values and non-negative drag. Angles outside the table
//! are wrapped into [-pi, pi].

use std::f64::consts::PI;

use crate::AeroError;

/// Largest gap allowed between the table ends and +-pi, rad (0.5 deg: tables written in degrees
/// with two decimals end at +-180.00 exactly; anything shorter is a truncated table).
const COVERAGE_TOL_RAD: f64 = 0.5 * PI / 180.0;

/// Lift and drag coefficients of one airfoil section against the angle of attack. Serialised as
/// its four tables (`name`, `alpha_rad`, `cl`, `cd`); read back through [`Polar::new`], so a
/// crafted table is an error and the lookup accelerator is rebuilt.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "PolarTables", into = "PolarTables")]
pub struct Polar {
    /// Name of the airfoil (or the file it was read from).
    pub name: String,
    /// Angles of attack, rad, strictly increasing, covering [-pi, pi].
    pub alpha_rad: Vec<f64>,
    /// Lift coefficient at each angle, -.
    pub cl: Vec<f64>,
    /// Drag coefficient at each angle, - (>= 0).
    pub cd: Vec<f64>,
    /// Start index of the table interval for each of `LOOKUP_BINS` equal angle bins over
    /// [-pi, pi) (an accelerator for `coefficients`; checked on use, so a table edited through
    /// the public fields is still interpolated correctly, by binary search).
    lookup: Vec<u32>,
}

/// The serialised form of a [`Polar`]: its tables without the accelerator.
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct PolarTables {
    name: String,
    alpha_rad: Vec<f64>,
    cl: Vec<f64>,
    cd: Vec<f64>,
}

impl From<Polar> for PolarTables {
    fn from(p: Polar) -> Self {
        PolarTables {
            name: p.name,
            alpha_rad: p.alpha_rad,
            cl: p.cl,
            cd: p.cd,
        }
    }
}

impl TryFrom<PolarTables> for Polar {
    type Error = AeroError;
    fn try_from(t: PolarTables) -> Result<Self, AeroError> {
        Polar::new(t.name, t.alpha_rad, t.cl, t.cd)
    }
}

/// Number of equal-width angle bins of the lookup accelerator (0.35 deg each).
const LOOKUP_BINS: usize = 1024;

impl Polar {
    /// A validated polar from tables in radians.
    pub fn new(
        name: impl Into<String>,
        alpha_rad: Vec<f64>,
        cl: Vec<f64>,
        cd: Vec<f64>,
    ) -> Result<Self, AeroError> {
        let mut p = Polar {
            name: name.into(),
            alpha_rad,
            cl,
            cd,
            lookup: Vec::new(),
        };
        p.validate()?;
        p.lookup = (0..LOOKUP_BINS)
            .map(|k| {
                let a = -PI + 2.0 * PI * k as f64 / LOOKUP_BINS as f64;
                p.alpha_rad.partition_point(|&v| v <= a).saturating_sub(1) as u32
            })
            .collect();
        Ok(p)
    }

    /// A validated polar from tables with the angle in degrees.
    pub fn from_degrees(
        name: impl Into<String>,
        alpha_deg: &[f64],
        cl: Vec<f64>,
        cd: Vec<f64>,
    ) -> Result<Self, AeroError> {
        Self::new(
            name,
            alpha_deg.iter().map(|a| a.to_radians()).collect(),
            cl,
            cd,
        )
    }

    fn err(&self, message: String) -> AeroError {
        AeroError::Polar {
            name: self.name.clone(),
            message,
        }
    }

    /// Check lengths, ordering, coverage of -180..180 deg, finiteness and Cd >= 0.
    pub fn validate(&self) -> Result<(), AeroError> {
        let n = self.alpha_rad.len();
        if n < 2 {
            return Err(self.err(format!("needs at least 2 angles, has {n}")));
        }
        if self.cl.len() != n || self.cd.len() != n {
            return Err(self.err(format!(
                "table lengths differ: {n} angles, {} Cl, {} Cd",
                self.cl.len(),
                self.cd.len()
            )));
        }
        for i in 0..n {
            let (a, l, d) = (self.alpha_rad[i], self.cl[i], self.cd[i]);
            if !(a.is_finite() && l.is_finite() && d.is_finite()) {
                return Err(self.err(format!(
                    "row {}: non-finite value (alpha {} deg, Cl {l}, Cd {d})",
                    i + 1,
                    a.to_degrees()
                )));
            }
            if d < 0.0 {
                return Err(self.err(format!(
                    "row {}: negative drag Cd = {d} at alpha = {:.3} deg",
                    i + 1,
                    a.to_degrees()
                )));
            }
            if i > 0 && a <= self.alpha_rad[i - 1] {
                return Err(self.err(format!(
                    "row {}: angles must increase strictly ({:.4} deg after {:.4} deg)",
                    i + 1,
                    a.to_degrees(),
                    self.alpha_rad[i - 1].to_degrees()
                )));
            }
        }
        let (lo, hi) = (self.alpha_rad[0], self.alpha_rad[n - 1]);
        if lo > -PI + COVERAGE_TOL_RAD || hi < PI - COVERAGE_TOL_RAD {
            return Err(self.err(format!(
                "must cover -180..180 deg, covers {:.2}..{:.2} deg (extrapolate it, e.g. Viterna)",
                lo.to_degrees(),
                hi.to_degrees()
            )));
        }
        Ok(())
    }

    /// `(Cl, Cd)` at `alpha_rad` by linear interpolation; the angle is wrapped into [-pi, pi);
    /// a non-finite angle gives NaN coefficients (never a panic).
    #[inline]
    pub fn coefficients(&self, alpha_rad: f64) -> (f64, f64) {
        if !alpha_rad.is_finite() {
            // No angle to look up: NaN coefficients, which the callers' finiteness checks report.
            return (f64::NAN, f64::NAN);
        }
        let mut a = alpha_rad;
        if !(-PI..PI).contains(&a) {
            a = (a + PI).rem_euclid(2.0 * PI) - PI;
        }
        let x = &self.alpha_rad;
        let n = x.len();
        if a <= x[0] {
            return (self.cl[0], self.cd[0]);
        }
        if a >= x[n - 1] {
            return (self.cl[n - 1], self.cd[n - 1]);
        }
        // first index i with x[i] > a (in 1..n): from the bin's start index, else binary search
        let bin = (((a + PI) / (2.0 * PI)) * LOOKUP_BINS as f64) as usize;
        let mut i = match self.lookup.get(bin) {
            Some(&j) if (j as usize) < n && x[j as usize] <= a => j as usize + 1,
            _ => x.partition_point(|&v| v <= a),
        };
        while i < n - 1 && x[i] <= a {
            i += 1;
        }
        if !(x[i - 1] <= a && a < x[i]) {
            i = x.partition_point(|&v| v <= a);
        }
        let (x0, x1) = (x[i - 1], x[i]);
        let t = (a - x0) / (x1 - x0);
        (
            self.cl[i - 1] + t * (self.cl[i] - self.cl[i - 1]),
            self.cd[i - 1] + t * (self.cd[i] - self.cd[i - 1]),
        )
    }

    /// Parse a CSV polar (`alpha_deg,cl,cd`; `#` comment lines and one header line allowed).
    pub fn from_csv_str(name: &str, text: &str, file: &str) -> Result<Self, AeroError> {
        let (mut a, mut l, mut d) = (Vec::new(), Vec::new(), Vec::new());
        for (k, line) in text.lines().enumerate() {
            let t = line.trim();
            if t.is_empty() || t.starts_with('#') || t.starts_with("alpha") {
                continue;
            }
            let f: Vec<&str> = t.split(',').map(str::trim).collect();
            if f.len() < 3 {
                return Err(AeroError::parse(
                    file,
                    k + 1,
                    format!("expected alpha_deg,cl,cd, found `{t}`"),
                ));
            }
            let mut v = [0.0; 3];
            for j in 0..3 {
                v[j] = f[j].parse::<f64>().map_err(|_| {
                    AeroError::parse(file, k + 1, format!("`{}` is not a number", f[j]))
                })?;
            }
            a.push(v[0]);
            l.push(v[1]);
            d.push(v[2]);
        }
        Self::from_degrees(name, &a, l, d).map_err(|e| AeroError::parse(file, 0, e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(name: &str) -> Polar {
        Polar::from_degrees(
            name,
            &[-180.0, 0.0, 10.0, 180.0],
            vec![0.0, 0.0, 1.0, 0.0],
            vec![0.1, 0.01, 0.02, 0.1],
        )
        .unwrap()
    }

    #[test]
    fn interpolates_linearly_and_wraps() {
        let p = flat("t");
        // halfway between 0 and 10 deg: exact linear midpoint
        let (cl, cd) = p.coefficients(5f64.to_radians());
        assert!((cl - 0.5).abs() < 1e-12 && (cd - 0.015).abs() < 1e-12);
        // 365 deg wraps to 5 deg
        let (cl2, _) = p.coefficients(365f64.to_radians());
        assert!((cl2 - 0.5).abs() < 1e-9);
    }

    #[test]
    fn accelerated_lookup_equals_plain_linear_interpolation() {
        // a non-uniform table (dense near 0, 3 rows elsewhere), queried on 20001 angles: the
        // bin accelerator must give exactly the interpolation found by a linear scan
        let mut a = vec![-180.0, -90.0];
        let mut x = -20.0;
        while x <= 20.0 {
            a.push(x);
            x += 0.37;
        }
        a.extend([90.0, 180.0]);
        let cl: Vec<f64> = a
            .iter()
            .map(|d: &f64| (d.to_radians() * 2.0).sin())
            .collect();
        let cd: Vec<f64> = a
            .iter()
            .map(|d: &f64| 0.01 + d.to_radians().sin().powi(2))
            .collect();
        let mut p = Polar::from_degrees("n", &a, cl, cd).unwrap();
        let check = |p: &Polar| {
            for k in 0..=20000 {
                let q = -PI + 2.0 * PI * k as f64 / 20000.0;
                let x = &p.alpha_rad;
                let mut i = 1;
                while i < x.len() - 1 && x[i] <= q {
                    i += 1;
                }
                let t = ((q - x[i - 1]) / (x[i] - x[i - 1])).clamp(0.0, 1.0);
                let want = p.cl[i - 1] + t * (p.cl[i] - p.cl[i - 1]);
                assert!((p.coefficients(q).0 - want).abs() < 1e-12, "{q}");
            }
        };
        check(&p);
        // editing the public table afterwards stays correct (the accelerator is verified)
        p.alpha_rad[5] -= 0.001;
        check(&p);
    }

    #[test]
    fn rejects_bad_tables() {
        let short = Polar::from_degrees("s", &[-10.0, 10.0], vec![0.0, 1.0], vec![0.01, 0.01]);
        assert!(short.unwrap_err().to_string().contains("-180..180"));
        let neg = Polar::from_degrees(
            "n",
            &[-180.0, 0.0, 180.0],
            vec![0.0, 0.0, 0.0],
            vec![0.1, -0.01, 0.1],
        );
        assert!(neg.unwrap_err().to_string().contains("negative drag"));
        let order =
            Polar::from_degrees("o", &[-180.0, 5.0, 0.0, 180.0], vec![0.0; 4], vec![0.1; 4]);
        assert!(order.unwrap_err().to_string().contains("increase"));
        let nan = Polar::from_degrees(
            "x",
            &[-180.0, 0.0, 180.0],
            vec![0.0, f64::NAN, 0.0],
            vec![0.1; 3],
        );
        assert!(nan.is_err());
    }
}
