//! The unsupported functions and the status queries.

use super::*;

fn unsupported(what: &str) -> Result<Status, FmuError> {
    Err(FmuError::new(format!(
        "{what} is not supported by this FMU"
    )))
}

pub fn get_directional_derivative<M: FmuModel>(c: Component) -> Status {
    let shown = |_: Version| "fmi2GetDirectionalDerivative(…)".to_string();
    with::<M>(c, Call::GetDirectionalDerivative, shown, |_| {
        unsupported("fmi2GetDirectionalDerivative (providesDirectionalDerivative=\"false\")")
    })
}

pub fn set_real_input_derivatives<M: FmuModel>(c: Component) -> Status {
    let shown = |_: Version| "fmi2SetRealInputDerivatives(…)".to_string();
    with::<M>(c, Call::SetRealInputDerivatives, shown, |_| {
        unsupported("fmi2SetRealInputDerivatives (canInterpolateInputs=\"false\")")
    })
}

pub fn get_real_output_derivatives<M: FmuModel>(c: Component) -> Status {
    let shown = |_: Version| "fmi2GetRealOutputDerivatives(…)".to_string();
    with::<M>(c, Call::GetRealOutputDerivatives, shown, |_| {
        unsupported("fmi2GetRealOutputDerivatives (maxOutputDerivativeOrder=\"0\")")
    })
}

pub fn cancel_step<M: FmuModel>(c: Component) -> Status {
    let shown = |_: Version| "fmi2CancelStep()".to_string();
    with::<M>(c, Call::CancelStep, shown, |_| {
        unsupported("fmi2CancelStep (steps never run asynchronously)")
    })
}

/// The status queries: `fmi2LastSuccessfulTime` and `fmi2Terminated` are answered, the others
/// (which concern asynchronous steps) give `fmi2Discard` as the standard prescribes.
pub unsafe fn get_status<M: FmuModel, T>(
    c: Component,
    kind: c_int,
    value: *mut T,
    answer: impl FnOnce(&Instance<M>, c_int) -> Option<T>,
) -> Status {
    let shown = |_: Version| format!("{}(s={kind})", Call::GetStatus.name());
    with::<M>(c, Call::GetStatus, shown, |inst| {
        if value.is_null() {
            return Err(FmuError::new("value is a null pointer"));
        }
        match answer(inst, kind) {
            Some(v) => {
                // SAFETY: non-null (checked): the master's writable status value.
                unsafe { value.write(v) };
                Ok(Status::Ok)
            }
            None => {
                inst.log.log(
                    Status::Discard,
                    Category::Warning,
                    &format!("status kind {kind} is not available for this function"),
                );
                Ok(Status::Discard)
            }
        }
    })
}

pub fn real_status<M>(inst: &Instance<M>, kind: c_int) -> Option<Real> {
    (kind == LAST_SUCCESSFUL_TIME).then_some(inst.last_successful_time)
}

pub fn boolean_status<M>(_: &Instance<M>, kind: c_int) -> Option<Boolean> {
    (kind == TERMINATED).then_some(FALSE)
}

pub fn status_status<M>(_: &Instance<M>, kind: c_int) -> Option<c_int> {
    (kind == DO_STEP_STATUS).then_some(Status::Ok as c_int)
}

pub fn no_status<M, T>(_: &Instance<M>, _: c_int) -> Option<T> {
    None
}
