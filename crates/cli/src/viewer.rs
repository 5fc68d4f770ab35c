//! The self-contained HTML replay viewer (`ares replay --html`). Under construction.
