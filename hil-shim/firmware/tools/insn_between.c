/* SPDX-License-Identifier: MIT OR Apache-2.0
 *
 * QEMU TCG plugin: counts the guest instructions executed from each execution of the
 * instruction at `start` to the next execution of the instruction at `end`, and prints
 * one line "insns N" per interval (QEMU log: run with `-d plugin -D FILE`).
 *
 * Build against the plugin header of the QEMU that runs it (Debian's 7.2 source package):
 *   gcc -shared -fPIC -O2 $(pkg-config --cflags glib-2.0) -I QEMU_SRC/include/qemu \
 *       insn_between.c -o libinsn_between.so
 * Use: qemu-system-arm ... -plugin ./libinsn_between.so,start=0xADDR,end=0xADDR -d plugin
 * The addresses are the entry points of two marker functions (Thumb bit cleared).
 */
#include <glib.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <qemu-plugin.h>

QEMU_PLUGIN_EXPORT int qemu_plugin_version = QEMU_PLUGIN_VERSION;

static uint64_t start_addr;
static uint64_t end_addr;
static uint64_t executed;
static uint64_t at_start;
static bool open_interval;

static void on_start(unsigned int vcpu, void *udata)
{
    at_start = executed;
    open_interval = true;
}

static void on_end(unsigned int vcpu, void *udata)
{
    char line[48];
    if (!open_interval) {
        return;
    }
    snprintf(line, sizeof line, "insns %" PRIu64 "\n", executed - at_start);
    qemu_plugin_outs(line);
    open_interval = false;
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    size_t n = qemu_plugin_tb_n_insns(tb);
    for (size_t i = 0; i < n; i++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        uint64_t vaddr = qemu_plugin_insn_vaddr(insn);
        if (vaddr == start_addr) {
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_start, QEMU_PLUGIN_CB_NO_REGS, NULL);
        }
        if (vaddr == end_addr) {
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_end, QEMU_PLUGIN_CB_NO_REGS, NULL);
        }
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &executed, 1);
    }
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info,
                                           int argc, char **argv)
{
    for (int i = 0; i < argc; i++) {
        if (strncmp(argv[i], "start=", 6) == 0) {
            start_addr = strtoull(argv[i] + 6, NULL, 0) & ~1ULL;
        } else if (strncmp(argv[i], "end=", 4) == 0) {
            end_addr = strtoull(argv[i] + 4, NULL, 0) & ~1ULL;
        } else {
            fprintf(stderr, "insn_between: unknown argument %s\n", argv[i]);
            return -1;
        }
    }
    if (start_addr == 0 || end_addr == 0) {
        fprintf(stderr, "insn_between: start= and end= are required\n");
        return -1;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
    return 0;
}
