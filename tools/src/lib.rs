//! Generators of the data tables aquatint ships; see `src/bin/`.
