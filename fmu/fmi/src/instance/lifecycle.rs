//! The life of an instance that both standards share: registering it, freeing it, debug
//! logging, the experiment's times and the step (each standard's own calls check their
//! arguments, then come here), leaving initialisation, terminating and resetting.

use super::*;
use std::ffi::c_int;

/// A new instance of `model` in the registry of live instances, as the master's handle.
pub(crate) fn register<M: FmuModel>(version: Version, model: M, log: Logger) -> Component {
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

/// `fmi2SetDebugLogging` and `fmi3SetDebugLogging`; `on` is the master's flag as FMI 2.0's int
/// (anything but 0 is true), so that the call log shows what the master passed.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: Component,
    on: c_int,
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
        let unknown = inst.log.set(on != 0, &names);
        if unknown.is_empty() {
            Ok(Status::Ok)
        } else {
            Err(FmuError::new(format!("unknown log categories {unknown:?}")))
        }
    })
}

impl<M: FmuModel> Instance<M> {
    /// The experiment's start and stop time (`fmi2SetupExperiment`, part of FMI 3.0's
    /// `fmi3EnterInitializationMode`).
    pub(crate) fn setup(&mut self, start_time: Real, stop: Option<Real>) -> Result<(), FmuError> {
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
    pub(crate) fn step(&mut self, time: Real, step: Real) -> Result<(), FmuError> {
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
