//! Herringbone planetary gear dynamics (paper section 2.2, eqs. 1-22 and 39-40, Table 2).
//!
//! Stage 3 of the windtrain pipeline. Work in progress: see issue 5.
