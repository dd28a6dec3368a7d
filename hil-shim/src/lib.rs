//! Hardware-in-the-loop shim: where the controller meets the winch and the link to the host.
#![no_std]
#![forbid(unsafe_code)]
