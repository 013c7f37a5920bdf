//! covib-coupling: work in progress.
