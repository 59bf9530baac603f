//! The plant FMU's shared library: the FMI 2.0 functions for the rapier cart-pole model of
//! `limbic_harness::plant_fmu`.

limbic::export_fmi2!(limbic_harness::plant_fmu::CartPolePlantFmu);
limbic::export_fmi3!(limbic_harness::plant_fmu::CartPolePlantFmu);
