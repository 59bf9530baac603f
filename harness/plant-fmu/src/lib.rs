//! The plant FMU's shared library: the FMI 2.0 and FMI 3.0 functions for the rapier cart-pole
//! model of `limbic_plants::fmu`.

limbic_fmi::export_fmi2!(limbic_plants::fmu::CartPolePlantFmu);
limbic_fmi::export_fmi3!(limbic_plants::fmu::CartPolePlantFmu);
