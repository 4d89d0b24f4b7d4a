//! Central pattern generators (seed 000 §3.1, seed 004 §3.3). Filled in by the CPG issue.
