//! covib-vehicle: work in progress.
