//! The one module of fmu-core with `unsafe`, shared by every version's glue: what a host passes
//! (arrays, out-parameters, strings, the instance and FMU-state handles) turned into references
//! after the checks of [`crate::host`], and the instance and FMU states allocated for and freed
//! by the host. Every function's safety contract is the FMI standard's for what the host passes;
//! what can be checked is checked (NULL, alignment, length, the instance and state tags), a
//! dangling pointer cannot be. The glue keeps what differs by its standard: the C signatures of
//! its functions and the call of its host's logger callback.

use std::ffi::{c_char, c_void, CStr};
use std::fmt;
use std::ptr;

use crate::categories::{LogCategory, LOG_EVENTS};
use crate::fault::{Fault, Status};
use crate::host::{check_array, check_pointer};
use crate::instance::{run, Core, Instance, State, Version};
use crate::logging::LogSink;
use crate::machine::Function;
use crate::model::FmuModel;
use crate::saved::SavedState;

/// The value behind `p` if it starts with the tag `tag` (`repr(C)`, tag first): NULL,
/// misaligned and untagged pointers are refused without reading past the tag.
///
/// # Safety
/// `p` is NULL or points to memory that may be read as a `T`.
unsafe fn tagged<'a, T>(p: *mut T, tag: u64) -> Option<&'a mut T> {
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: non-NULL and aligned; only the leading tag is read before a reference is taken.
    (unsafe { p.cast::<u64>().read() } == tag).then(|| unsafe { &mut *p })
}

/// The instance behind the host's handle `c`, if it is one of this model's.
///
/// # Safety
/// `c` is NULL or points to memory that may be read as an `Instance<V, M>`.
pub unsafe fn instance_mut<'a, V: Version, M: FmuModel>(
    c: *mut c_void,
) -> Option<&'a mut Instance<V, M>> {
    // SAFETY: as the caller guarantees.
    unsafe { tagged(c.cast::<Instance<V, M>>(), V::INSTANCE_TAG) }.filter(|i| i.magic_ok())
}

/// Runs `body` for the instance behind `c` in the shared guard ([`run`]: the panic guard, the
/// state-machine check, a refused call logged and returned as Error).
///
/// # Safety
/// `c` is NULL or points to memory that may be read as an `Instance<V, M>`.
pub unsafe fn with_instance<V: Version, M: FmuModel>(
    c: *mut c_void,
    call: V::Call,
    body: impl FnOnce(&mut Instance<V, M>) -> Result<Status, Fault>,
) -> Status {
    // SAFETY: as the caller guarantees; after a panic the guard looks the instance up again only
    // when the body's borrow has ended.
    run(|| unsafe { instance_mut::<V, M>(c) }, call, body)
}

/// Frees the instance behind `c` (NULL and foreign handles are ignored), its end logged by
/// `call`.
///
/// # Safety
/// As [`instance_mut`]; the host gives up `c`.
pub unsafe fn free_instance<V: Version, M: FmuModel>(c: *mut c_void, call: V::Call) {
    // SAFETY: as the caller guarantees.
    if let Some(instance) = unsafe { instance_mut::<V, M>(c) } {
        let freed = format!("{}: instance freed", call.name());
        instance.logger.log(Status::Ok, LOG_EVENTS, &freed);
        instance.clear_magic();
        // SAFETY: allocated by Box::into_raw at instantiation, tag checked just now.
        drop(unsafe { Box::from_raw(c.cast::<Instance<V, M>>()) });
    }
}

/// A host array of `n` elements; `n == 0` is an empty slice whatever the pointer.
///
/// # Safety
/// If `n > 0` and `p` is not NULL, `p` points to `n` readable elements.
pub unsafe fn slice<'a, T>(
    p: *const T,
    n: usize,
    argument: &'static str,
) -> Result<&'a [T], Fault> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(p, n, argument)?;
    // SAFETY: checked non-NULL, aligned and of a representable size; the caller vouches for n.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// As [`slice()`], writable.
///
/// # Safety
/// If `n > 0` and `p` is not NULL, `p` points to `n` writable elements.
pub unsafe fn slice_mut<'a, T>(
    p: *mut T,
    n: usize,
    argument: &'static str,
) -> Result<&'a mut [T], Fault> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(p, n, argument)?;
    // SAFETY: as in `slice`.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A writable out-parameter.
///
/// # Safety
/// `p` is NULL or points to a writable `T` that outlives `'a` and is not otherwise borrowed.
pub unsafe fn out<'a, T>(p: *mut T, argument: &'static str) -> Result<&'a mut T, Fault> {
    check_pointer(p, argument, "is not aligned for its type")?;
    // SAFETY: non-NULL and aligned; the caller vouches for the rest.
    Ok(unsafe { &mut *p })
}

/// A host string, `None` for NULL.
///
/// # Safety
/// `s` is NULL or a NUL-terminated string.
pub unsafe fn string(s: *const c_char) -> Option<String> {
    // SAFETY: as the caller guarantees.
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// The host's `n` strings (`argument`), each refused if NULL.
///
/// # Safety
/// `p` points to `n` pointers that are NULL or NUL-terminated strings (or `n` is 0).
pub unsafe fn strings(
    p: *const *const c_char,
    n: usize,
    argument: &'static str,
) -> Result<Vec<String>, Fault> {
    // SAFETY: as the caller guarantees.
    let pointers = unsafe { slice(p, n, argument) }?;
    // SAFETY: as the caller guarantees.
    let strings = pointers.iter().map(|s| unsafe { string(*s) });
    let null = Fault::NullArgument {
        argument: "categories[i]",
    };
    strings.collect::<Option<_>>().ok_or(null)
}

/// The FMU state behind the handle `state` (the function's argument `argument`), if it is one
/// of the FMU `instance` belongs to.
///
/// # Safety
/// `state` is NULL or an FMU-state handle of this FMU that was not freed.
pub unsafe fn saved<'a, V: Version, M: FmuModel>(
    instance: &Instance<V, M>,
    state: *mut c_void,
    argument: &'static str,
) -> Result<&'a mut SavedState<V, M>, Fault> {
    let p = state.cast::<SavedState<V, M>>();
    check_pointer(p, argument, "is not an FMU state of this FMU")?;
    let foreign = || {
        let reason = "is not an FMU state of this FMU (or was freed)";
        Fault::invalid(argument, format!("{p:p}"), reason)
    };
    // SAFETY: non-NULL and aligned; as the caller guarantees.
    let saved = unsafe { tagged(p, V::STATE_TAG) };
    saved
        .filter(|s| s.is_ours(instance.identity))
        .ok_or_else(foreign)
}

/// Keeps the core `save` returns in the FMU state `*state`: a new one when it is NULL, else the
/// given one overwritten in place; `save` runs only once `*state` passed its checks.
///
/// # Safety
/// `state` is NULL or points to a writable FMU-state handle that is NULL or one of this FMU's.
pub unsafe fn keep<V: Version, M: FmuModel>(
    instance: &Instance<V, M>,
    state: *mut *mut c_void,
    save: impl FnOnce() -> Core<M, State<V>>,
) -> Result<Status, Fault> {
    let [handle, pointee] = V::STATE_ARGUMENTS;
    // SAFETY: as the caller guarantees.
    let slot = unsafe { out(state, handle) }?;
    if slot.is_null() {
        let saved = SavedState::<V, M>::new(instance.identity, save());
        *slot = Box::into_raw(Box::new(saved)).cast();
    } else {
        // SAFETY: as the caller guarantees.
        unsafe { saved(instance, *slot, pointee) }?.core = save();
    }
    Ok(Status::Ok)
}

/// Frees the FMU state `*state` and sets it to NULL; NULL is ignored.
///
/// # Safety
/// As [`keep`].
pub unsafe fn free_state<V: Version, M: FmuModel>(
    instance: &Instance<V, M>,
    state: *mut *mut c_void,
) -> Result<Status, Fault> {
    let [handle, pointee] = V::STATE_ARGUMENTS;
    // SAFETY: as the caller guarantees.
    let slot = unsafe { out(state, handle) }?;
    if !slot.is_null() {
        // SAFETY: as the caller guarantees.
        unsafe { saved(instance, *slot, pointee) }?.clear_magic();
        // NULL first: a panic in the model's Drop still frees the memory while unwinding.
        let p = std::mem::replace(slot, ptr::null_mut());
        // SAFETY: allocated by Box::into_raw in `keep`, tag checked just now; the host gives up
        // the handle.
        drop(unsafe { Box::from_raw(p.cast::<SavedState<V, M>>()) });
    }
    Ok(Status::Ok)
}

/// Writes a glue's C-ABI functions from a table. After the glue's `Version`, model trait, handle
/// type, status type and function enum, each entry `fn name(arguments) = Call |instance, call|
/// body;` becomes `pub unsafe fn name<M: Model>(c: Handle, arguments) -> Status`, which runs
/// `body` for the instance behind `c` inside [`with_instance`] (the panic guard, then the state
/// machine's check of `Call`, which may carry a type name: `Get("Float64")`). Every function's
/// safety contract is the standard's for what the host passes (the glue's module
/// documentation).
#[macro_export]
macro_rules! glue_functions {
    ($version:ty, $model:path, $handle:ty, $status:ty, $calls:ident;
     $($(#[$attr:meta])* fn $name:ident($($arg:ident: $t:ty),*) = $call:ident $(($type_name:literal))? |$i:ident, $c:ident| $body:expr;)*) => {$(
        $(#[$attr])*
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $name<M: $model>(c: $handle, $($arg: $t),*) -> $status {
            let $c = $calls::$call$(($type_name))?;
            // SAFETY: as the caller guarantees.
            unsafe { $crate::ffi::with_instance::<$version, M>(c, $c, |$i| $body) }.into()
        }
    )*};
}

/// One message for the host's logger: about the instance `instance_name`, with the status and
/// category it is sent under.
#[derive(Clone, Copy, Debug)]
pub struct Message<'a> {
    pub instance_name: &'a str,
    pub status: Status,
    pub category: LogCategory,
    pub text: &'a str,
}

/// How a version's glue calls its host's logger callback, whose C signature is the standard's.
pub trait LoggerCallback: 'static {
    /// The callback type of the version's headers (an `Option` of an `extern "C" fn`).
    type Callback: Copy + fmt::Debug + Send;

    /// Passes `message` to `callback`, if the host gave one, with the host's `environment`.
    ///
    /// # Safety
    /// `callback` and `environment` are what the host passed at instantiation.
    unsafe fn call(callback: Self::Callback, environment: *mut c_void, message: Message<'_>);
}

/// The host's logger callback and its environment pointer, as instantiation received them.
#[derive(Clone, Copy, Debug)]
pub struct HostLogger<C: LoggerCallback> {
    pub callback: C::Callback,
    pub environment: *mut c_void,
}

// The environment pointer is opaque to the FMU and only handed back to the host's callback; the
// host owns its thread-safety (one instance is never called from two threads at once).
unsafe impl<C: LoggerCallback> Send for HostLogger<C> {}

impl<C: LoggerCallback> LogSink for HostLogger<C> {
    fn send(&self, instance_name: &str, status: Status, category: LogCategory, text: &str) {
        let message = Message {
            instance_name,
            status,
            category,
            text,
        };
        // SAFETY: both are what the host passed at instantiation.
        unsafe { C::call(self.callback, self.environment, message) }
    }
}

/// SerializedFMUStateSize: the size of the FMU state `state` into `*size`.
///
/// # Safety
/// `state` as for [`saved`]; `size` is NULL or points to a writable `usize`.
pub unsafe fn state_size<V: Version, M: FmuModel>(
    instance: &Instance<V, M>,
    state: *mut c_void,
    size: *mut usize,
) -> Result<Status, Fault> {
    // SAFETY: as the caller guarantees.
    let size = unsafe { out(size, "size") }?;
    // SAFETY: as the caller guarantees.
    let saved = unsafe { saved(instance, state, V::STATE_ARGUMENTS[0]) }?;
    *size = instance.serialize(saved)?.len();
    Ok(Status::Ok)
}

/// SerializeFMUState: the bytes of the FMU state `state` into the host's buffer of `size`
/// bytes, which must be what `size_function` (SerializedFMUStateSize) returned.
///
/// # Safety
/// `state` as for [`saved`]; `buffer` points to `size` writable bytes (or `size` is 0).
pub unsafe fn serialize_state<V: Version, M: FmuModel>(
    instance: &Instance<V, M>,
    state: *mut c_void,
    (buffer, size): (*mut u8, usize),
    size_function: V::Call,
) -> Result<Status, Fault> {
    // SAFETY: as the caller guarantees.
    let saved = unsafe { saved(instance, state, V::STATE_ARGUMENTS[0]) }?;
    let bytes = instance.serialize_sized(saved, size, size_function)?;
    // SAFETY: as the caller guarantees.
    unsafe { slice_mut(buffer, size, "serializedState") }?.copy_from_slice(&bytes);
    Ok(Status::Ok)
}

/// DeserializeFMUState: the host's `size` bytes checked completely before anything is written,
/// then kept in `*state` (reused when not NULL).
///
/// # Safety
/// `bytes` points to `size` readable bytes (or `size` is 0); `state` as for [`keep`].
pub unsafe fn deserialize_state<V: Version, M: FmuModel>(
    instance: &Instance<V, M>,
    (bytes, size): (*const u8, usize),
    state: *mut *mut c_void,
) -> Result<Status, Fault> {
    // SAFETY: as the caller guarantees.
    unsafe { out(state, V::STATE_ARGUMENTS[0]) }?;
    // SAFETY: as the caller guarantees.
    let core = instance.deserialize(unsafe { slice(bytes, size, "serializedState") }?)?;
    // SAFETY: as the caller guarantees.
    unsafe { keep(instance, state, || core) }
}

/// Writes a glue's six FMU-state functions (Get, Set, Free, SerializedSize, Serialize,
/// Deserialize), which take the same arguments in FMI 2.0 and 3.0, through
/// [`glue_functions!`](crate::glue_functions): after the glue's `Version`, model trait, handle,
/// status and function enum, its byte type of serialized states and each function's name with its
/// function-enum variant.
#[macro_export]
macro_rules! fmu_state_functions {
    ($version:ty, $model:path, $handle:ty, $status:ty, $calls:ident, $byte:ty;
     $get:ident = $get_call:ident, $set:ident = $set_call:ident, $free:ident = $free_call:ident,
     $size:ident = $size_call:ident, $ser:ident = $ser_call:ident, $de:ident = $de_call:ident $(,)?) => {
        $crate::glue_functions! { $version, $model, $handle, $status, $calls;
            #[doc = concat!(stringify!($get_call), ": a new FMU state, or the given one overwritten in place.")]
            fn $get(state: *mut *mut ::std::ffi::c_void) = $get_call |i, call| $crate::ffi::keep(i, state, || i.save(call));
            #[doc = concat!(stringify!($set_call), ": restores values, time and lifecycle state (also the way back after an error).")]
            fn $set(state: *mut ::std::ffi::c_void) = $set_call |i, call| i.restore(call, $crate::ffi::saved(i, state, <$version as $crate::instance::Version>::STATE_ARGUMENTS[0])?);
            #[doc = concat!(stringify!($free_call), ": `*state == NULL` is ignored; `*state` is set to NULL.")]
            fn $free(state: *mut *mut ::std::ffi::c_void) = $free_call |i, _call| $crate::ffi::free_state(i, state);
            #[doc = concat!(stringify!($size_call), ".")]
            fn $size(state: *mut ::std::ffi::c_void, size: *mut usize) = $size_call |i, _call| $crate::ffi::state_size(i, state, size);
            #[doc = concat!(stringify!($ser_call), ": `size` must be what ", stringify!($size_call), " returned.")]
            fn $ser(state: *mut ::std::ffi::c_void, serialized_state: *mut $byte, size: usize) = $ser_call |i, _call|
                $crate::ffi::serialize_state(i, state, (serialized_state.cast(), size), $calls::$size_call);
            #[doc = concat!(stringify!($de_call), ": checks the bytes completely before anything is written; `*state` is reused when not NULL.")]
            fn $de(serialized_state: *const $byte, size: usize, state: *mut *mut ::std::ffi::c_void) = $de_call |i, _call|
                $crate::ffi::deserialize_state(i, (serialized_state.cast(), size), state);
        }
    };
}
