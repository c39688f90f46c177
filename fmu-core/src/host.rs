//! Checks of the pointers a host passes, before a glue turns them into references: NULL,
//! alignment and a representable array length, each refusal a [`Fault`] naming the argument.
//! Nothing is dereferenced here; the glue's `unsafe` code does that after these checks.

use crate::fault::Fault;

/// NULL and misaligned pointers refused; `misaligned` says what a misaligned one is not.
pub fn check_pointer<T>(
    p: *const T,
    argument: &'static str,
    misaligned: &'static str,
) -> Result<(), Fault> {
    if p.is_null() {
        return Err(Fault::NullArgument { argument });
    }
    if !p.is_aligned() {
        return Err(Fault::invalid(argument, format!("{p:p}"), misaligned));
    }
    Ok(())
}

/// A host array of `n > 0` elements: not NULL, aligned, and no larger than an allocation can be.
pub fn check_array<T>(p: *const T, n: usize, argument: &'static str) -> Result<(), Fault> {
    check_pointer(p, argument, "is not aligned for its type")?;
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(Fault::invalid(
            argument,
            n,
            "is not a possible array length",
        ));
    }
    Ok(())
}
