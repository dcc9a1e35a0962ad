//! The cases of a campaign and the self-contained case file of each.
//!
//! DLC 1.2 runs every wind-speed bin of the climate ([`crate::climate::ClimateConfig::bins`]) at
//! its centre speed, with the normal turbulence model's sigma_1 = I_ref (0.75 V + 5.6 m/s) as the
//! longitudinal turbulence intensity sigma_1 / V (IEC 61400-1 Ed. 3 section 6.3.1.3), at each
//! yaw misalignment (set as the rotor stage's `aero.yaw_misalignment_rad`), for `seeds_per_bin`
//! turbulence seeds. The case id is
//! `b{bin:02}-y{yaw:02}-s{seed:02}` (0-based indices), so it sorts in bin order.
//!
//! Each case's turbulence seed is a hash of the campaign seed and the case id (SplitMix64 of
//! FNV-1a): the same campaign gives the same seeds on any machine, in any order, and adding
//! seeds or bins leaves the existing cases' seeds alone. Each case stands for
//! `bin hours / (yaw angles x seeds)` lifetime hours.
//!
//! A [`CaseFile`] holds everything one case needs (its scenario with speed, turbulence, seed and
//! duration filled in, the analysis settings, the campaign hash): `windtrain campaign run-case`
//! runs one with nothing else at hand, as a batch scheduler's array job does.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use windtrain_core::Validate;
use windtrain_wind::TurbulenceLevel;

use super::config::{FatigueSettings, ResolvedCampaign, fnv1a64, nominal_torque};
use crate::climate::WindBins;
use windtrain_fatigue::DelConfig;
use windtrain_study::StudyError;
use windtrain_study::scenario::Scenario;

/// Format tag of a case file.
pub const CASE_FILE_FORMAT: &str = "windtrain-campaign-case/2";

/// One case of a campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseSpec {
    /// Position in the campaign (0-based).
    pub index: usize,
    /// File-name-safe id, `b{bin}-y{yaw}-s{seed}`.
    pub id: String,
    /// Wind-speed bin (0-based).
    pub bin: usize,
    /// Yaw-angle index (0-based).
    pub yaw_index: usize,
    /// Seed index within the bin (0-based).
    pub seed_index: usize,
    /// Hub-height mean wind speed simulated (the bin centre), m/s.
    pub wind_speed_m_s: f64,
    /// Yaw misalignment, deg.
    pub yaw_misalignment_deg: f64,
    /// Longitudinal turbulence intensity sigma_1 / V (normal turbulence model), dimensionless.
    pub turbulence_intensity: f64,
    /// Turbulence seed (derived from the campaign seed and the id).
    pub seed: u64,
    /// Lifetime hours the case stands for, h.
    pub hours: f64,
}

/// How a case's results are analysed (the same for every case of a campaign).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Analysis {
    /// Start-up transient left out, s.
    pub transient_s: f64,
    /// DEL exponents and reference cycles.
    pub del: DelConfig,
    /// Carrier-torque bin edges of the LDD and K_gamma, N m.
    pub torque_edges_n_m: Vec<f64>,
    /// Keep the case's time series (`DIR/series/<id>.outb`; the campaign's `time_series`).
    /// Absent when off, so the case hashes of existing campaigns do not change.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub time_series: bool,
}

/// Everything one case needs: `windtrain campaign run-case` reads nothing else.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseFile {
    /// [`CASE_FILE_FORMAT`].
    pub format: String,
    /// Hash of the campaign the case belongs to.
    pub campaign_hash: String,
    /// The case.
    pub case: CaseSpec,
    /// The scenario of the case (speed, turbulence, seed and duration filled in).
    pub scenario: Scenario,
    /// How its results are analysed.
    pub analysis: Analysis,
    /// Hash of what runs: the campaign hash, the case, its scenario and its analysis
    /// ([`case_hash`]); a case file whose content does not match it is refused.
    pub case_hash: String,
}

/// Hash of what a case runs (16 hex digits, FNV-1a 64 of the canonical JSON of the campaign
/// hash, the case spec, the scenario and the analysis settings).
pub fn case_hash(file: &CaseFile) -> Result<String, StudyError> {
    let v = serde_json::json!({
        "campaign_hash": file.campaign_hash,
        "case": file.case,
        "scenario": file.scenario.to_value()?,
        "analysis": file.analysis,
    });
    Ok(super::config::hash_json(&v))
}

/// SplitMix64 finaliser (Steele, Lea and Flood 2014): spreads a 64-bit value over all bits.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The turbulence seed of case `id` in a campaign of seed `campaign_seed`. Kept below 2^53 so
/// that it survives a round trip through a JSON number or a Python float.
pub fn case_seed(campaign_seed: u64, id: &str) -> u64 {
    splitmix64(campaign_seed ^ fnv1a64(id.as_bytes())) >> 11
}

/// The analysis settings of a campaign.
pub fn analysis(c: &ResolvedCampaign) -> Result<Analysis, StudyError> {
    let f: &FatigueSettings = &c.config.fatigue;
    Ok(Analysis {
        transient_s: transient_s(c),
        del: f.del.clone(),
        torque_edges_n_m: f.edges(nominal_torque(&c.base)?),
        time_series: c.config.time_series,
    })
}

/// Start-up transient left out of every case when the campaign gives none, s: long enough for
/// the controller and the rotor to settle from the steady start (issue 19).
pub const DEFAULT_TRANSIENT_S: f64 = 30.0;

/// The transient a campaign's cases leave out, s: `transient_s` if given, else the larger of the
/// base's `simulation.transient_s` and [`DEFAULT_TRANSIENT_S`], at most half the case duration.
pub fn transient_s(c: &ResolvedCampaign) -> f64 {
    c.config.transient_s.unwrap_or_else(|| {
        c.base
            .simulation
            .transient_s
            .max(DEFAULT_TRANSIENT_S)
            .min(0.5 * c.config.duration_s)
    })
}

/// The wind bins of a campaign.
pub fn bins(c: &ResolvedCampaign) -> Result<WindBins, StudyError> {
    Ok(c.config.climate.bins().map_err(|e| e.prefixed("climate"))?)
}

/// Every case of the campaign, bin slowest, then yaw, then seed.
pub fn cases(c: &ResolvedCampaign) -> Result<Vec<CaseSpec>, StudyError> {
    let b = bins(c)?;
    let yaws = &c.config.yaw_misalignment_deg;
    let n_seeds = c.config.seeds_per_bin;
    let share = (yaws.len() * n_seeds) as f64;
    let mut out = Vec::new();
    for (ib, bin) in b.bins.iter().enumerate() {
        for (iy, yaw) in yaws.iter().enumerate() {
            for is in 0..n_seeds {
                let id = crate::folder::case_id(ib, iy, is);
                out.push(CaseSpec {
                    index: out.len(),
                    seed: case_seed(c.config.seed, &id),
                    id,
                    bin: ib,
                    yaw_index: iy,
                    seed_index: is,
                    wind_speed_m_s: bin.centre_m_s,
                    yaw_misalignment_deg: *yaw,
                    turbulence_intensity: bin.sigma_ntm_m_s / bin.centre_m_s,
                    hours: bin.hours / share,
                });
            }
        }
    }
    Ok(out)
}

/// The scenario of `case`: the base with the case's speed, turbulence intensity, seed, yaw
/// misalignment (`aero.yaw_misalignment_rad`) and the campaign's duration and transient.
pub fn case_scenario(c: &ResolvedCampaign, case: &CaseSpec) -> Result<Scenario, StudyError> {
    let mut s = c.base.clone();
    s.simulation.duration_s = c.config.duration_s;
    s.simulation.transient_s = transient_s(c);
    s.simulation.seed = case.seed;
    s.wind.mean_speed_m_s = case.wind_speed_m_s;
    s.wind.turbulence_level = TurbulenceLevel::Intensity {
        turbulence_intensity: case.turbulence_intensity,
    };
    s.aero.yaw_misalignment_rad = case.yaw_misalignment_deg.to_radians();
    if c.config.steady_start {
        crate::start::set_steady_start(&mut s, case.wind_speed_m_s)
            .map_err(|e| prefixed(e, &format!("case {}: steady start", case.id)))?;
    }
    s.validate()
        .map_err(|e| e.prefixed(&format!("case {}", case.id)))?;
    Ok(s)
}

/// The case file of `case` in the campaign.
pub fn case_file(c: &ResolvedCampaign, case: CaseSpec) -> Result<CaseFile, StudyError> {
    let mut f = CaseFile {
        format: CASE_FILE_FORMAT.into(),
        campaign_hash: c.hash.clone(),
        scenario: case_scenario(c, &case)?,
        case,
        analysis: analysis(c)?,
        case_hash: String::new(),
    };
    f.case_hash = case_hash(&f)?;
    Ok(f)
}

/// The case files of every case of the campaign.
pub fn case_files(c: &ResolvedCampaign) -> Result<Vec<CaseFile>, StudyError> {
    cases(c)?
        .into_iter()
        .map(|case| case_file(c, case))
        .collect()
}

/// A study error with `prefix` in front of its message (configuration errors keep their type).
fn prefixed(e: StudyError, prefix: &str) -> StudyError {
    match e {
        StudyError::Config(c) => StudyError::Config(c.prefixed(prefix)),
        StudyError::Data(m) => StudyError::Data(format!("{prefix}: {m}")),
        e => e,
    }
}

/// Where the case file of `id` is written by `plan` under `dir` (the id checked: a name, not a
/// path).
pub fn plan_path(dir: &Path, id: &str) -> Result<PathBuf, StudyError> {
    crate::folder::id_path(dir, "plan", id, ".json")
}

/// Read a case file: its format tag, its id (a case id that matches its bin, yaw and seed
/// indices, never a path), its content against its own `case_hash` (an edited scenario or case
/// is refused), its scenario's validity.
pub fn read_case_file(path: &Path) -> Result<CaseFile, StudyError> {
    let source = path.display().to_string();
    let parse = |message: String| {
        StudyError::Config(windtrain_core::ConfigError::Parse {
            source_name: source.clone(),
            message,
        })
    };
    let text = windtrain_core::fsio::read_utf8(path).map_err(|e| StudyError::io(path, e))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| parse(format!("not a campaign case file: {e}")))?;
    let format = v.get("format").and_then(|f| f.as_str()).unwrap_or("");
    if format != CASE_FILE_FORMAT {
        return Err(parse(format!(
            "format \"{format}\" is not \"{CASE_FILE_FORMAT}\" (written by another windtrain version? plan the campaign again)"
        )));
    }
    if let Some(id) = v.pointer("/case/id").and_then(|i| i.as_str()) {
        crate::folder::check_case_id(id, &source, "case.id")?;
    }
    let f: CaseFile =
        serde_json::from_value(v).map_err(|e| parse(format!("not a campaign case file: {e}")))?;
    let c = &f.case;
    let own = crate::folder::case_id(c.bin, c.yaw_index, c.seed_index);
    if c.id != own {
        return Err(parse(format!(
            "case.id = {:?} does not match case.bin, case.yaw_index and case.seed_index (which give {own:?})",
            c.id
        )));
    }
    if case_hash(&f)? != f.case_hash {
        return Err(parse(format!(
            "the case's content does not match its case_hash {}: the scenario, the case or the analysis settings were edited after `plan` (plan the campaign again instead)",
            f.case_hash
        )));
    }
    f.scenario
        .validate()
        .map_err(|e| e.prefixed(&format!("{}: scenario", path.display())))?;
    Ok(f)
}
