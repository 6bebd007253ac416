//! wsm library
