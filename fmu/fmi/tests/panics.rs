//! The FMI layer with a model written to misbehave: a panic inside a call is caught, logged
//! and returned as fmi2Fatal, after which the instance refuses everything but being freed.

use limbic_fmi::glue;
use limbic_fmi::types::{CallbackFunctions, Status, CO_SIMULATION};
use limbic_fmi::{Causality, FmuError, FmuModel, Logger, VarType, Variability, Variable};
use std::path::Path;
use std::ptr::{null, null_mut};

struct Panicky {
    vars: Vec<Variable>,
    x: f64,
}

impl FmuModel for Panicky {
    fn instantiate(_: Option<&Path>, _: &str, _: &Logger) -> Result<Self, FmuError> {
        let v = Variable::new(
            "x",
            0,
            VarType::Real,
            (Causality::Input, Variability::Continuous),
            "x",
        );
        Ok(Panicky {
            vars: vec![v],
            x: 0.0,
        })
    }
    fn variables(&self) -> &[Variable] {
        &self.vars
    }
    fn exit_initialization(&mut self, _: &Logger) -> Result<(), FmuError> {
        Ok(())
    }
    fn get_real(&self, _: u32) -> f64 {
        self.x
    }
    fn get_integer(&self, _: u32) -> i32 {
        0
    }
    fn get_boolean(&self, _: u32) -> bool {
        false
    }
    fn set_real(&mut self, _: u32, v: f64) -> Result<(), FmuError> {
        self.x = v;
        Ok(())
    }
    fn set_integer(&mut self, _: u32, _: i32) -> Result<(), FmuError> {
        Ok(())
    }
    fn set_boolean(&mut self, _: u32, _: bool) -> Result<(), FmuError> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, _: f64, _: &Logger) -> Result<(), FmuError> {
        if self.x > 1.0 {
            panic!("x = {} is too large for this model", self.x);
        }
        Ok(())
    }
    fn reset(&mut self) -> Result<(), FmuError> {
        Ok(())
    }
    fn save_state(&self) -> Vec<u8> {
        self.x.to_le_bytes().to_vec()
    }
    fn check_state(&self, b: &[u8]) -> Result<(), FmuError> {
        if b.len() == 8 {
            Ok(())
        } else {
            Err(FmuError::new("8 bytes"))
        }
    }
    fn restore_state(&mut self, b: &[u8], _: &Logger) -> Result<(), FmuError> {
        self.check_state(b)?;
        self.x = f64::from_le_bytes(b.try_into().unwrap());
        Ok(())
    }
}

#[test]
fn a_panic_becomes_fmi2_fatal_and_the_instance_is_closed() {
    let callbacks = CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    unsafe {
        let c = glue::instantiate::<Panicky>(
            c"p".as_ptr(),
            CO_SIMULATION,
            c"{g}".as_ptr(),
            null(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(glue::enter_initialization_mode::<Panicky>(c), Status::Ok);
        assert_eq!(glue::exit_initialization_mode::<Panicky>(c), Status::Ok);
        assert_eq!(glue::do_step::<Panicky>(c, 0.0, 0.1, 1), Status::Ok);
        assert_eq!(
            glue::set_real::<Panicky>(c, [0].as_ptr(), 1, [2.0].as_ptr()),
            Status::Ok
        );
        assert_eq!(glue::do_step::<Panicky>(c, 0.1, 0.1, 1), Status::Fatal);
        let mut v = [0.0];
        assert_eq!(
            glue::get_real::<Panicky>(c, [0].as_ptr(), 1, v.as_mut_ptr()),
            Status::Error
        );
        assert_eq!(
            glue::reset::<Panicky>(c),
            Status::Error,
            "no reset after fmi2Fatal"
        );
        assert_eq!(glue::do_step::<Panicky>(c, 0.1, 0.1, 1), Status::Error);
        glue::free_instance::<Panicky>(c);
    }
}
