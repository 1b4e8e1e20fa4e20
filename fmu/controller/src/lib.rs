//! Controller FMU: placeholder until the control library is wrapped on the `fmu` layer
//! (a variable table + `impl fmu::FmuModel` + `fmu::export_fmi2!`, like `fmu/plant`).
