//! hilight: movies of light reflection, after J. F. Blinn, "Models of Light
//! Reflection for Computer Synthesized Pictures" (SIGGRAPH 1977).
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod brdf;
