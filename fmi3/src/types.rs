//! The C types of the FMI 3.0 headers (fmi3PlatformTypes.h, fmi3FunctionTypes.h). Values that
//! arrive *from* the host are plain integers here: `fmi3Boolean` (C `bool`) is a `u8`, read as
//! true when non-zero, because a Rust `bool` holding anything but 0 or 1 would be undefined
//! behaviour; the enumerations the host passes (`fmi3DependencyKind` out-arrays aside) are `c_int`.

#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use std::ffi::{c_char, c_void};

/// An FMU instance (a `Box<Instance<M>>` behind the pointer).
pub type fmi3Instance = *mut c_void;
/// The host's context pointer, passed back to its callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// A saved FMU state (a `Box<SavedState<M>>` behind the pointer).
pub type fmi3FMUState = *mut c_void;
/// Value reference of a variable.
pub type fmi3ValueReference = u32;
/// 32-bit float.
pub type fmi3Float32 = f32;
/// 64-bit float.
pub type fmi3Float64 = f64;
/// 8-bit signed integer.
pub type fmi3Int8 = i8;
/// 8-bit unsigned integer.
pub type fmi3UInt8 = u8;
/// 16-bit signed integer.
pub type fmi3Int16 = i16;
/// 16-bit unsigned integer.
pub type fmi3UInt16 = u16;
/// 32-bit signed integer.
pub type fmi3Int32 = i32;
/// 32-bit unsigned integer.
pub type fmi3UInt32 = u32;
/// 64-bit signed integer.
pub type fmi3Int64 = i64;
/// 64-bit unsigned integer.
pub type fmi3UInt64 = u64;
/// C99 `bool`, one byte: [`fmi3True`] or [`fmi3False`] (any non-zero value is read as true).
pub type fmi3Boolean = u8;
/// Character.
pub type fmi3Char = c_char;
/// NUL-terminated UTF-8 string.
pub type fmi3String = *const fmi3Char;
/// Byte of a serialized FMU state or of a Binary value.
pub type fmi3Byte = u8;
/// A Binary value.
pub type fmi3Binary = *const fmi3Byte;
/// A Clock value (C `bool`).
pub type fmi3Clock = u8;

/// fmi3Boolean true.
pub const fmi3True: fmi3Boolean = 1;
/// fmi3Boolean false.
pub const fmi3False: fmi3Boolean = 0;

/// `fmi3DependencyKind` (written into host arrays by fmi3GetVariableDependencies).
pub type fmi3DependencyKind = std::ffi::c_int;
/// `fmi3IntervalQualifier` (written by the interval functions, which this FMU has no use for).
pub type fmi3IntervalQualifier = std::ffi::c_int;

/// Status returned by every FMI 3.0 function (only produced by the FMU, so a Rust enum is safe).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum fmi3Status {
    fmi3OK = 0,
    fmi3Warning = 1,
    fmi3Discard = 2,
    fmi3Error = 3,
    fmi3Fatal = 4,
}

impl From<fmu_core::Status> for fmi3Status {
    /// The one place where the glue's status becomes FMI 3.0's.
    fn from(status: fmu_core::Status) -> fmi3Status {
        match status {
            fmu_core::Status::Ok => fmi3Status::fmi3OK,
            fmu_core::Status::Warning => fmi3Status::fmi3Warning,
            fmu_core::Status::Discard => fmi3Status::fmi3Discard,
            fmu_core::Status::Error => fmi3Status::fmi3Error,
            fmu_core::Status::Fatal => fmi3Status::fmi3Fatal,
        }
    }
}

/// `fmi3LogMessageCallback`: unlike FMI 2.0 there is no format string, the message is plain text.
pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;

/// `fmi3IntermediateUpdateCallback` (never called: providesIntermediateUpdate = false).
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;

/// `fmi3ClockUpdateCallback` (Scheduled Execution, not provided).
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
/// `fmi3LockPreemptionCallback` (Scheduled Execution, not provided).
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
/// `fmi3UnlockPreemptionCallback` (Scheduled Execution, not provided).
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

/// `fmi3Version` of the headers this FMU implements.
pub const VERSION: &std::ffi::CStr = c"3.0";
