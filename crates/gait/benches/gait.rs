//! Benchmarks: reference evaluation at one t, filter and derivatives of a 2.5 s record.
fn main() {}
