//! Rotor aerodynamics by blade element momentum theory (paper section 2.4, eqs. 37-38, Table 1).
//!
//! Stage 2 of the windtrain pipeline. Work in progress: see issue 4.
