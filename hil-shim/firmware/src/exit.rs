//! Ends the QEMU run with a status code, through the semihosting call
//! `SYS_EXIT_EXTENDED` (Arm semihosting specification 2.0, operation `0x20`).
//!
//! The argument block is `[ADP_Stopped_ApplicationExit (0x20026), status]`; QEMU exits
//! with `status` as its process exit code (`-semihosting-config enable=on` required).
//! On a board without a debugger attached the call traps; that firmware has no use for it.

/// Semihosting operation number of `SYS_EXIT_EXTENDED`.
const SYS_EXIT_EXTENDED: usize = 0x20;
/// Reason code `ADP_Stopped_ApplicationExit`.
const APPLICATION_EXIT: usize = 0x2_0026;

/// Exits QEMU with `status` (0 = success).
pub fn exit(status: u32) -> ! {
    let block = [APPLICATION_EXIT, status as usize];
    // SAFETY: the semihosting call reads the two-word block, which lives on this stack
    // frame for the duration of the call; it does not return under QEMU.
    #[allow(unsafe_code)]
    unsafe {
        cortex_m_semihosting::syscall(SYS_EXIT_EXTENDED, &block);
    }
    loop {
        cortex_m::asm::wfi();
    }
}
