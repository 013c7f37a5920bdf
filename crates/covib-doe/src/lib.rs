//! covib-doe: work in progress.
