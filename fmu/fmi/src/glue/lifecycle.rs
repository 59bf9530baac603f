//! Instantiation, the initialisation and termination calls, and the step.

use super::*;

pub fn get_types_platform() -> FmiString {
    c"default".as_ptr()
}

pub fn get_version() -> FmiString {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: null on any failure, logged through the master's logger when it gave one.
pub unsafe fn instantiate<M: FmuModel>(
    name: FmiString,
    fmu_type: c_int,
    guid: FmiString,
    resource_location: FmiString,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    logging_on: Boolean,
) -> Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-null (checked): the master's callback table, read once.
    let callbacks = unsafe { *functions };
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the master's NUL-terminated strings (null refused by c_str), here and below.
        let name_str = unsafe { c_str(name, "instanceName") };
        let log = Logger::new(
            Some(callbacks),
            name_str.as_deref().unwrap_or("(unnamed)"),
            logging_on != FALSE,
        );
        let built = (|| {
            name_str.map_err(|e| FmuError::new(e.message.clone()))?;
            if fmu_type != CO_SIMULATION {
                return Err(FmuError::new(format!(
                    "fmuType {fmu_type}: this FMU supports Co-Simulation (1) only"
                )));
            }
            let guid = unsafe { c_str(guid, "fmuGUID") }?;
            let resources = if resource_location.is_null() {
                None
            } else {
                let uri = unsafe { c_str(resource_location, "fmuResourceLocation") }?;
                Some(resource_path(uri).map_err(FmuError::new)?)
            };
            let model = M::instantiate(resources.as_deref(), guid, &log)?;
            Ok(model)
        })();
        match built {
            Ok(model) => register(Version::Fmi2, model, log),
            Err(e) => {
                log.error(&format!("fmi2Instantiate: {}", e.message));
                std::ptr::null_mut()
            }
        }
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// A new instance of `model` in the registry of live instances, as the master's handle.
pub(super) fn register<M: FmuModel>(version: Version, model: M, log: Logger) -> Component {
    let mut by_vr: [Vec<Option<u16>>; 4] = Default::default();
    for (i, v) in model.variables().iter().enumerate() {
        let table = &mut by_vr[type_index(v.ty)];
        let vr = v.value_reference as usize;
        if table.len() <= vr {
            table.resize(vr + 1, None);
        }
        table[vr] = Some(i as u16);
    }
    let inst = Box::new(Instance {
        magic: INSTANCE_MAGIC,
        version,
        state: State::Instantiated,
        log,
        model,
        by_vr,
        last_successful_time: 0.0,
        expected_time: None,
    });
    let c = Box::into_raw(inst) as Component;
    registry::INSTANCES.insert(c as *const ());
    c
}

/// `fmi2FreeInstance`, allowed in every state (also `Fatal`, where the standard allows nothing:
/// freeing cannot make an instance worse, and refusing would leak it).
pub fn free_instance<M: FmuModel>(c: Component) {
    // A pointer that is not a live instance, or one that another call still holds, is left
    // alone (freeing it would be undefined behaviour; the master's error leaks it at worst).
    let Ok(mut claim) = Claimed::<M>::new(c) else {
        return;
    };
    let Some(inst) = claim.instance() else {
        return;
    };
    inst.magic = FREED_MAGIC;
    let p = inst as *mut Instance<M>;
    if registry::INSTANCES.remove(c as *const (), true).is_err() {
        return;
    }
    std::mem::forget(claim);
    // SAFETY: `p` came from `Box::into_raw` in `instantiate`, is no longer in the registry (no
    // later call can reach it) and the claim that guarded it is gone: this is the last use.
    let boxed = unsafe { Box::from_raw(p) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
}

pub unsafe fn set_debug_logging<M: FmuModel>(
    c: Component,
    on: Boolean,
    n: usize,
    categories: *const FmiString,
) -> Status {
    let shown = |v: Version| {
        // SAFETY: the master's array of `n` category names, each a NUL-terminated string.
        let names: Vec<String> = unsafe { slice(categories, n, "categories") }
            .map(|ps| {
                ps.iter()
                    .map(|&p| unsafe { c_str(p, "category") }.unwrap_or("?").to_string())
                    .collect()
            })
            .unwrap_or_default();
        let f = v.prefix();
        format!("{f}SetDebugLogging(loggingOn={on}, nCategories={n}, categories={names:?})")
    };
    with::<M>(c, Call::SetDebugLogging, shown, |inst| {
        let mut names = Vec::with_capacity(n);
        // SAFETY: the master's array of `n` category names.
        for &p in unsafe { slice(categories, n, "categories") }? {
            // SAFETY: each category name is the master's NUL-terminated string.
            names.push(unsafe { c_str(p, "category") }?.to_string());
        }
        let unknown = inst.log.set(on != FALSE, &names);
        if unknown.is_empty() {
            Ok(Status::Ok)
        } else {
            Err(FmuError::new(format!("unknown log categories {unknown:?}")))
        }
    })
}

pub fn setup_experiment<M: FmuModel>(
    c: Component,
    tolerance_defined: Boolean,
    tolerance: Real,
    start_time: Real,
    stop_time_defined: Boolean,
    stop_time: Real,
) -> Status {
    let shown = |_: Version| {
        format!(
            "fmi2SetupExperiment(toleranceDefined={tolerance_defined}, tolerance={tolerance}, \
             startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time})"
        )
    };
    with::<M>(c, Call::SetupExperiment, shown, |inst| {
        let stop = (stop_time_defined != FALSE).then_some(stop_time);
        inst.setup(start_time, stop)?;
        Ok(Status::Ok)
    })
}

impl<M: FmuModel> Instance<M> {
    /// The experiment's start and stop time (`fmi2SetupExperiment`, part of FMI 3.0's
    /// `fmi3EnterInitializationMode`).
    pub(super) fn setup(&mut self, start_time: Real, stop: Option<Real>) -> Result<(), FmuError> {
        if !start_time.is_finite() || stop.is_some_and(|s| s.is_nan() || s < start_time) {
            return Err(FmuError::new(format!(
                "startTime {start_time} / stopTime {stop:?} are not a time interval"
            )));
        }
        self.model.setup_experiment(start_time, stop);
        self.last_successful_time = start_time;
        self.expected_time = None;
        Ok(())
    }

    /// One communication step from `time` (both standards' DoStep after its own checks).
    pub(super) fn step(&mut self, time: Real, step: Real) -> Result<(), FmuError> {
        if !time.is_finite() || !step.is_finite() || step <= 0.0 {
            return Err(FmuError::new(format!(
                "currentCommunicationPoint {time}, communicationStepSize {step}: need finite \
                 values and a positive step"
            )));
        }
        if let Some(expected) = self.expected_time {
            // Masters compute communication points in their own arithmetic: allow a rounding
            // error, but not a gap or an overlap.
            if (time - expected).abs() > 1e-6 * step + 1e-12 * expected.abs() {
                return Err(FmuError::new(format!(
                    "currentCommunicationPoint {time} does not continue the last step, which \
                     ended at {expected}"
                )));
            }
        }
        self.model.do_step(time, step, &self.log)?;
        self.last_successful_time = time + step;
        self.expected_time = Some(time + step);
        Ok(())
    }
}

pub fn enter_initialization_mode<M: FmuModel>(c: Component) -> Status {
    let shown = |_: Version| "fmi2EnterInitializationMode()".to_string();
    with::<M>(c, Call::EnterInitializationMode, shown, |inst| {
        inst.state = State::InitializationMode;
        Ok(Status::Ok)
    })
}

pub fn exit_initialization_mode<M: FmuModel>(c: Component) -> Status {
    let shown = |v: Version| format!("{}ExitInitializationMode()", v.prefix());
    with::<M>(c, Call::ExitInitializationMode, shown, |inst| {
        inst.model.exit_initialization(&inst.log)?;
        inst.state = State::StepComplete;
        Ok(Status::Ok)
    })
}

pub fn terminate<M: FmuModel>(c: Component) -> Status {
    let shown = |v: Version| format!("{}Terminate()", v.prefix());
    with::<M>(c, Call::Terminate, shown, |inst| {
        inst.state = State::Terminated;
        Ok(Status::Ok)
    })
}

pub fn reset<M: FmuModel>(c: Component) -> Status {
    let shown = |v: Version| format!("{}Reset()", v.prefix());
    with::<M>(c, Call::Reset, shown, |inst| {
        inst.model.reset()?;
        inst.state = State::Instantiated;
        inst.last_successful_time = 0.0;
        inst.expected_time = None;
        Ok(Status::Ok)
    })
}

pub fn do_step<M: FmuModel>(c: Component, time: Real, step: Real, no_set_prior: Boolean) -> Status {
    let shown = |_: Version| {
        format!(
            "fmi2DoStep(currentCommunicationPoint={time}, communicationStepSize={step}, \
             noSetFMUStatePriorToCurrentPoint={no_set_prior})"
        )
    };
    with::<M>(c, Call::DoStep, shown, |inst| {
        inst.step(time, step)?;
        Ok(Status::Ok)
    })
}
