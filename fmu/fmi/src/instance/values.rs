//! Setting variable values, as both standards do it: value references, types, settable
//! states, ranges, and FMI 3.0's `nValues`.

use super::*;

/// FMI 3.0's `nValues` must be `nValueReferences`: every limbic variable is a scalar.
pub(crate) fn same_count(n: usize, n_values: usize) -> Result<(), FmuError> {
    if n == n_values {
        Ok(())
    } else {
        Err(FmuError::new(format!(
            "nValues = {n_values} for {n} value references: every variable of this FMU is a \
             scalar, so they must be equal"
        )))
    }
}

/// A non-finite value is an error; one outside the declared range too, unless `warn`: then it
/// is the warning to log (None: inside the range).
fn check_range(v: &Variable, value: f64, warn: bool) -> Result<Option<String>, FmuError> {
    if !value.is_finite() {
        return Err(FmuError::new(format!(
            "{} = {value}: not a finite number; nothing was computed from it",
            v.name
        )));
    }
    if v.min.is_some_and(|lo| value < lo) || v.max.is_some_and(|hi| value > hi) {
        let message = format!(
            "{} = {value} is outside [{}, {}]",
            v.name,
            v.min.unwrap_or(f64::NEG_INFINITY),
            v.max.unwrap_or(f64::INFINITY)
        );
        if !warn {
            return Err(FmuError::new(message));
        }
        return Ok(Some(message));
    }
    Ok(None)
}

/// Set values one by one after checking them all (variable, type, state, value), so a refused
/// call changes nothing. `as_real` gives the value's range-checked number (None: no range). A
/// value the model takes outside its range (`FmuModel::warns_out_of_range`) is set, logged as
/// a warning, and the call returns Warning.
///
/// # Safety
///
/// `vr` and `value` are the master's arrays of `n` elements (or null, refused).
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn set_values<M: FmuModel, T: Copy + std::fmt::Debug>(
    c: Component,
    (call, fmi): (Call, &str),
    ty: VarType,
    vr: *const ValueReference,
    (n, n_values): (usize, Option<usize>),
    value: *const T,
    as_real: fn(T) -> Option<f64>,
    set: fn(&mut M, u32, T) -> Result<(), FmuError>,
) -> Status {
    let shown = |_: Version| {
        // SAFETY: the master's arrays of `n` elements, by the caller's contract.
        let (vrs, vals) = unsafe { (shown_array(vr, n), shown_array(value, n)) };
        match n_values {
            None => format!("{fmi}(vr={vrs}, nvr={n}, value={vals})"),
            Some(nv) => format!("{fmi}(vr={vrs}, nvr={n}, values={vals}, nValues={nv})"),
        }
    };
    with::<M>(c, call, shown, |inst| {
        if let Some(nv) = n_values {
            same_count(n, nv)?;
        }
        // SAFETY: the master's arrays of `n` elements, by the caller's contract.
        let (vrs, vals) = unsafe { (slice(vr, n, "vr")?, slice(value, n, "value")?) };
        let mut warned = false;
        for (&r, &x) in vrs.iter().zip(vals) {
            let var = inst.settable(ty, r)?;
            if let Some(x) = as_real(x) {
                let warn = inst.model.warns_out_of_range(r);
                if let Some(message) = check_range(var, x, warn)? {
                    inst.log.warning(&format!(
                        "{message}: taken with a warning (the model's out-of-range policy)"
                    ));
                    warned = true;
                }
            }
        }
        for (&r, &x) in vrs.iter().zip(vals) {
            set(&mut inst.model, r, x)?;
        }
        Ok(if warned { Status::Warning } else { Status::Ok })
    })
}
