//! The controller FMU's shared library: every FMI 2.0 and FMI 3.0 Co-Simulation function, for the
//! controller model of `limbic-controller-fmu`. The task comes from the FMU's `resources/task.json`, so
//! one library serves every task (`limbic fmu build` copies it in as `<modelIdentifier>.so`).

limbic_fmi::export_fmi2!(limbic_controller_fmu::ControllerFmu);
limbic_fmi::export_fmi3!(limbic_controller_fmu::ControllerFmu);
