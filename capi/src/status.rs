//! The status every function returns.

/// Status: the result was written.
pub const STATUS_OK: i32 = 0;
/// Status: an argument was a null pointer; nothing was written.
pub const STATUS_NULL_POINTER: i32 = 1;
