//! `ares plot`. Under construction.
