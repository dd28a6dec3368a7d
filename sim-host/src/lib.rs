//! Host simulator of the spinning tether: full and averaged dynamics.
