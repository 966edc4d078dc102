//! Cross-crate integration tests, one module per area (one test binary, as ripgrep and parry do).

mod actuated_arm;
mod parallel_shoulder;
mod pipeline;
mod serial_arm_dh;
