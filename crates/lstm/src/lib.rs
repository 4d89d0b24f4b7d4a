//! LSTM inference and BPTT gradients (seed 000 §3.3). Filled in by the LSTM issue.
