//! Every registered figure, in `--list` order: the pipeline's own check, then each paper's.

use workspace_sweep::figure::FigureSpec;

/// All figures.
pub fn all() -> Vec<FigureSpec> {
    let mut v = workspace_sweep::figures::figures();
    v.extend(parallel_shoulder::figures::figures());
    v.extend(serial_arm_dh::korayem::figures::figures());
    v.extend(actuated_arm::figures::figures());
    v
}
