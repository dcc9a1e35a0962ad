//! Shared pieces of windtrain that every stage uses and that hold no physics.
//!
//! - [`config`]: strict loading of serde configuration structs from TOML or JSON, with
//!   `path.to.field=value` overrides validated exactly like a file.
//! - [`validate`]: the [`Validate`] trait and range checks whose errors name the field, its
//!   value and the allowed range.
//! - [`progress`]: a progress counter and cancel flag shared between a long computation and
//!   whoever shows progress (the CLI's bar, the Python module's tqdm, Ctrl-C handlers).
//! - [`threads`]: running a computation on a rayon pool of a chosen size, and the one bound on a
//!   thread count that the command line and the Python module share.
//! - [`fsio`]: whole files only (temporary name, then rename), and one reader of input files
//!   (regular files only, bounded, UTF-8 or Latin-1 text).
//! - [`alloc`]: large output buffers reserved up front, a refusal as an error.
//! - [`inflow`]: the [`Inflow`] contract between a wind field and the rotor (velocity at a point
//!   and time), so that the wind and aerodynamics stages are siblings that the study wires.
//! - [`error_kind`]: [`ErrorKind`], the classification of every stage error that the front ends
//!   map to exit codes and exception classes.

pub mod alloc;
pub mod config;
pub mod error_kind;
pub mod fsio;
pub mod inflow;
pub mod outdir;
pub mod progress;
pub mod threads;
pub mod validate;

pub use config::{
    ConfigFormat, apply_override, expand_shortcuts, from_str_strict, load, load_value, merge,
    to_string,
};
pub use error_kind::{ErrorKind, HasKind};
pub use inflow::{Inflow, InflowExtent, UniformInflow};
pub use outdir::{OutDir, OutDirError};
pub use progress::{Cancelled, Progress};
pub use threads::with_threads;
pub use validate::{ConfigError, Validate};
