//! The C functions: argument checks, panics caught, errors recorded.
//!
//! Every function that can fail returns an `int32_t` [`ErrorCode`] (0 on
//! success) and leaves the message in [`cuegen_last_error`]; no panic
//! crosses the boundary. Handles are used from one thread at a time.

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::slice;

use crate::chain::OpenChain;
use crate::controller::{settings_table, Command, OpenMpc};
use crate::error::{self, Error, ErrorCode};

/// Runs `f`, catching a panic, and returns its code (recording the
/// message of a failure).
fn guard(f: impl FnOnce() -> Result<(), Error>) -> i32 {
    let result = catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        Err(Error::Panic(message))
    });
    match result {
        Ok(()) => ErrorCode::None as i32,
        Err(e) => error::record(&e) as i32,
    }
}

/// `p` as a reference, or the error naming the argument.
///
/// # Safety
/// `p` is NULL or valid for reads as a `T`.
unsafe fn deref<'a, T>(p: *const T, what: &'static str) -> Result<&'a T, Error> {
    unsafe { p.as_ref() }.ok_or(Error::Null(what))
}

/// `n` values at `p`, or the error naming the argument.
///
/// # Safety
/// `p` is NULL or valid for reads of `n` values.
unsafe fn values<'a>(p: *const f64, n: usize, what: &'static str) -> Result<&'a [f64], Error> {
    if p.is_null() {
        return Err(Error::Null(what));
    }
    Ok(unsafe { slice::from_raw_parts(p, n) })
}

/// `s` as UTF-8.
///
/// # Safety
/// `s` is NULL or a NUL-terminated string.
unsafe fn text<'a>(s: *const c_char, what: &'static str) -> Result<&'a str, Error> {
    if s.is_null() {
        return Err(Error::Null(what));
    }
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .map_err(|_| Error::Utf8(what))
}

/// Opens a chain: a preset by name (`"sapphire-space"`) or a TOML
/// configuration file by path, in its exact variant. Returns 0 and
/// stores the handle in `*out` (free it with `cuegen_chain_free`), or an
/// error code (`*out` untouched).
///
/// # Safety
/// `preset_or_config_path` is NULL or a NUL-terminated string; `out` is
/// NULL or valid for a write.
#[no_mangle]
pub unsafe extern "C" fn cuegen_chain_open(
    preset_or_config_path: *const c_char,
    out: *mut *mut OpenChain,
) -> i32 {
    guard(|| {
        let name = unsafe { text(preset_or_config_path, "preset_or_config_path") }?;
        if out.is_null() {
            return Err(Error::Null("out"));
        }
        let chain = OpenChain::open(name)?;
        unsafe { out.write(Box::into_raw(Box::new(chain))) };
        Ok(())
    })
}

/// Number of DoF of `chain` (0 for NULL).
///
/// # Safety
/// `chain` is NULL or a live handle from `cuegen_chain_open`.
#[no_mangle]
pub unsafe extern "C" fn cuegen_chain_dof(chain: *const OpenChain) -> usize {
    unsafe { chain.as_ref() }.map_or(0, OpenChain::dof)
}

/// Name of DoF `index` of `chain` (`"x_h"`), NUL-terminated and owned by
/// the chain; NULL for a NULL chain or an index past the last DoF.
///
/// # Safety
/// `chain` is NULL or a live handle from `cuegen_chain_open`.
#[no_mangle]
pub unsafe extern "C" fn cuegen_chain_dof_name(
    chain: *const OpenChain,
    index: usize,
) -> *const c_char {
    unsafe { chain.as_ref() }
        .and_then(|c| c.c_dof_name(index))
        .map_or(std::ptr::null(), |n| n.as_ptr())
}

/// Copies the workspace limits of `chain` (`dof` entries each, SI units:
/// m and rad, their rates) into the arrays given; any pointer may be NULL
/// to skip that limit.
///
/// # Safety
/// `chain` is NULL or a live handle; each array is NULL or valid for
/// `dof` writes.
#[no_mangle]
pub unsafe extern "C" fn cuegen_chain_limits(
    chain: *const OpenChain,
    q_min: *mut f64,
    q_max: *mut f64,
    qd_min: *mut f64,
    qd_max: *mut f64,
    qdd_min: *mut f64,
    qdd_max: *mut f64,
) -> i32 {
    guard(|| {
        let chain = unsafe { deref(chain, "chain") }?;
        let l = mpc::Chain::limits(chain.chain());
        for (dst, src) in [
            (q_min, &l.q_min),
            (q_max, &l.q_max),
            (qd_min, &l.qd_min),
            (qd_max, &l.qd_max),
            (qdd_min, &l.qdd_min),
            (qdd_max, &l.qdd_max),
        ] {
            if !dst.is_null() {
                unsafe { slice::from_raw_parts_mut(dst, src.len()) }.copy_from_slice(src);
            }
        }
        Ok(())
    })
}

/// Evaluates `y = [f_x, f_y, f_z, omega_x, omega_y, omega_z]` (specific
/// force at the driver's head and body rates, body frame, SI units) at
/// `(q, qd, qdd)` (`dof` entries each) into `y` (6 entries) and, unless
/// `jacobian` is NULL, the dense Jacobian `∂y/∂[q, qd, qdd]` (6 × 3·dof,
/// row-major) into `jacobian`. NaN or infinite inputs are an error.
/// Allocates nothing.
///
/// # Safety
/// Each pointer is NULL or valid for its number of entries; `chain` is
/// NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn cuegen_chain_eval(
    chain: *const OpenChain,
    q: *const f64,
    qd: *const f64,
    qdd: *const f64,
    y: *mut f64,
    jacobian: *mut f64,
) -> i32 {
    guard(|| {
        let chain = unsafe { deref(chain, "chain") }?;
        let n = chain.dof();
        let (q, qd, qdd) = unsafe {
            (
                values(q, n, "q")?,
                values(qd, n, "qd")?,
                values(qdd, n, "qdd")?,
            )
        };
        let y = unsafe { (y as *mut [f64; 6]).as_mut() }.ok_or(Error::Null("y"))?;
        let jacobian =
            (!jacobian.is_null()).then(|| unsafe { slice::from_raw_parts_mut(jacobian, 18 * n) });
        chain.eval(q, qd, qdd, y, jacobian)
    })
}

/// Builds an MPC (RTI mode) on a copy of `chain`, with the settings of
/// `mpc_toml_or_null`: TOML text with an `[mpc]` table as in a
/// configuration file (`"[mpc]\nhorizon = 20\n"`; its keys over the
/// defaults), or NULL for the chain's own settings (its configuration's
/// `[mpc]` table, the defaults for a preset). Returns 0 and stores the
/// handle in `*out` (free it with `cuegen_mpc_free`), or an error code
/// (`*out` untouched); errors in the text name `mpc_toml`, the line, the
/// column and the field.
///
/// # Safety
/// `chain` is NULL or a live handle; `mpc_toml_or_null` is NULL or a
/// NUL-terminated string; `out` is NULL or valid for a write.
#[no_mangle]
pub unsafe extern "C" fn cuegen_mpc_new(
    chain: *const OpenChain,
    mpc_toml_or_null: *const c_char,
    out: *mut *mut OpenMpc,
) -> i32 {
    guard(|| {
        let chain = unsafe { deref(chain, "chain") }?;
        let settings = if mpc_toml_or_null.is_null() {
            None
        } else {
            let toml = unsafe { text(mpc_toml_or_null, "mpc_toml_or_null") }?;
            Some(settings_table(toml, Path::new("mpc_toml"))?)
        };
        if out.is_null() {
            return Err(Error::Null("out"));
        }
        let mpc = OpenMpc::new(chain, settings, mpc::Mode::Rti)?;
        unsafe { out.write(Box::into_raw(Box::new(mpc))) };
        Ok(())
    })
}

/// Horizon of `mpc` in steps: the rows of the reference window of
/// `cuegen_mpc_step` (0 for NULL).
///
/// # Safety
/// `mpc` is NULL or a live handle from `cuegen_mpc_new`.
#[no_mangle]
pub unsafe extern "C" fn cuegen_mpc_horizon(mpc: *const OpenMpc) -> usize {
    unsafe { mpc.as_ref() }.map_or(0, OpenMpc::horizon)
}

/// Controller step of `mpc`, s: the sample time of the reference rows
/// and of the loop (NaN for NULL).
///
/// # Safety
/// `mpc` is NULL or a live handle from `cuegen_mpc_new`.
#[no_mangle]
pub unsafe extern "C" fn cuegen_mpc_dt(mpc: *const OpenMpc) -> f64 {
    unsafe { mpc.as_ref() }.map_or(f64::NAN, OpenMpc::dt)
}

/// One control step from the measured `q`, `qd` (`dof` entries each) on
/// `reference` (horizon × 6, row-major: `f_x f_y f_z omega_x omega_y
/// omega_z` per row at `dt`, row 0 now) into `*out`. A NaN or infinite
/// reference entry returns `CUEGEN_ERROR_NON_FINITE` with the MPC's safe
/// fallback command in `*out` (apply it); on any other error `*out` is
/// untouched. Allocates nothing after `cuegen_mpc_new` (with `solver =
/// "clarabel"`, Clarabel allocates once inside each solve).
///
/// # Safety
/// `mpc` is NULL or a live handle; `q`, `qd` are NULL or valid for `dof`
/// entries, `reference` for horizon × 6; `out` is NULL or valid for a
/// write.
#[no_mangle]
pub unsafe extern "C" fn cuegen_mpc_step(
    mpc: *mut OpenMpc,
    q: *const f64,
    qd: *const f64,
    reference: *const f64,
    out: *mut Command,
) -> i32 {
    guard(|| {
        let mpc = unsafe { mpc.as_mut() }.ok_or(Error::Null("mpc"))?;
        let n = mpc.dof();
        let (q, qd) = unsafe { (values(q, n, "q")?, values(qd, n, "qd")?) };
        if reference.is_null() {
            return Err(Error::Null("reference"));
        }
        let reference =
            unsafe { slice::from_raw_parts(reference.cast::<[f64; 6]>(), mpc.horizon()) };
        let out = unsafe { out.as_mut() }.ok_or(Error::Null("out"))?;
        mpc.step(q, qd, reference, out)
    })
}

/// The message of this thread's last failed call, with file, line,
/// column and field where there is one: NUL-terminated, owned by the
/// library, valid until the next failing call on this thread; `""` if no
/// call has failed.
#[no_mangle]
pub extern "C" fn cuegen_last_error() -> *const c_char {
    error::last_error().cast()
}

/// Frees a chain (NULL is ignored). MPCs built on it stay valid.
///
/// # Safety
/// `chain` is NULL or a live handle, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn cuegen_chain_free(chain: *mut OpenChain) {
    if !chain.is_null() {
        drop(unsafe { Box::from_raw(chain) });
    }
}

/// Frees an MPC (NULL is ignored).
///
/// # Safety
/// `mpc` is NULL or a live handle, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn cuegen_mpc_free(mpc: *mut OpenMpc) {
    if !mpc.is_null() {
        drop(unsafe { Box::from_raw(mpc) });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A panic inside a call becomes `CUEGEN_ERROR_INTERNAL` with the
    /// panic's message, on every payload type.
    #[test]
    fn panics_are_caught_and_reported() {
        let last = || {
            unsafe { CStr::from_ptr(cuegen_last_error()) }
                .to_str()
                .unwrap()
                .to_owned()
        };
        assert_eq!(guard(|| panic!("boom {}", 1)), ErrorCode::Internal as i32);
        assert_eq!(last(), "internal error (panic): boom 1");
        assert_eq!(guard(|| panic!("static")), ErrorCode::Internal as i32);
        assert_eq!(last(), "internal error (panic): static");
        assert_eq!(guard(|| Ok(())), ErrorCode::None as i32);
        assert_eq!(
            last(),
            "internal error (panic): static",
            "success keeps the last error"
        );
    }

    /// Messages longer than the buffer are cut at a character boundary
    /// and stay NUL-terminated.
    #[test]
    fn long_messages_are_truncated() {
        let long = "é".repeat(5000);
        guard(|| Err(Error::Table(long.clone())));
        let message = unsafe { CStr::from_ptr(cuegen_last_error()) }
            .to_str()
            .unwrap();
        assert!(message.len() < 2048 && message.len() > 2000);
        assert!(long.starts_with(message));
    }
}
