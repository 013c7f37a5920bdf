//! covib-road: work in progress.
