//! Signal processing for motion capture: filters, gap filling, resampling, derivatives, metrics.
