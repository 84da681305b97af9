/* insn_ranges: a QEMU TCG plugin that counts the guest instructions a run executes, in total
 * and inside address ranges [LO, HI) (e.g. functions, from their symbol address and size):
 *
 *     qemu-system-arm ... -d plugin -plugin libinsn_ranges.so,range=NAME:0xLO:0xHI,range=...
 *
 * When QEMU exits it writes to QEMU's log, one line per range in argument order after the total:
 *
 *     insn_ranges: total N
 *     insn_ranges: NAME N
 *
 * The counts are exact: at translation, every block gets an inline add of its instruction count
 * to the total, and every instruction inside a range an inline add of 1 to that range's counter
 * (an instruction in overlapping ranges counts in each). The counters are plain, not atomic: one
 * vCPU. Built and run by xtask/src/insn_count.rs (`cargo xtask fw-bench`). */
#include "qemu_plugin_api.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

QEMU_PLUGIN_EXPORT int qemu_plugin_version = QEMU_PLUGIN_VERSION;

struct range {
    char name[64];
    uint64_t lo, hi; /* [lo, hi) */
    uint64_t count;  /* instructions executed inside */
};

static struct range *ranges;
static size_t n_ranges;
static uint64_t total;

/* Parses "NAME:LO:HI" (LO and HI as strtoull base 0: 0x... hex or decimal); 0 on success. */
static int parse_range(const char *spec, struct range *r)
{
    const char *colon = strchr(spec, ':');
    char *end;
    if (colon == NULL || colon == spec || (size_t)(colon - spec) >= sizeof r->name) {
        return -1;
    }
    memcpy(r->name, spec, (size_t)(colon - spec));
    r->name[colon - spec] = '\0';
    r->lo = strtoull(colon + 1, &end, 0);
    if (end == colon + 1 || *end != ':') {
        return -1;
    }
    const char *hi = end + 1;
    r->hi = strtoull(hi, &end, 0);
    if (end == hi || *end != '\0' || r->hi < r->lo) {
        return -1;
    }
    r->count = 0;
    return 0;
}

/* A block is being translated: attach the counters that its execution will bump. */
static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    (void)id;
    size_t n = qemu_plugin_tb_n_insns(tb);
    qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &total, n);
    for (size_t i = 0; i < n; i++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        /* The instruction's own address (even on Thumb: the mode bit is not part of it). */
        uint64_t pc = qemu_plugin_insn_vaddr(insn);
        for (size_t k = 0; k < n_ranges; k++) {
            if (pc >= ranges[k].lo && pc < ranges[k].hi) {
                qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64,
                                                           &ranges[k].count, 1);
            }
        }
    }
}

static void report(qemu_plugin_id_t id, void *userdata)
{
    (void)id;
    (void)userdata;
    char line[128];
    snprintf(line, sizeof line, "insn_ranges: total %" PRIu64 "\n", total);
    qemu_plugin_outs(line);
    for (size_t k = 0; k < n_ranges; k++) {
        snprintf(line, sizeof line, "insn_ranges: %s %" PRIu64 "\n", ranges[k].name,
                 ranges[k].count);
        qemu_plugin_outs(line);
    }
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc,
                                           char **argv)
{
    (void)info;
    ranges = calloc((size_t)argc + 1, sizeof *ranges);
    if (ranges == NULL) {
        return -1;
    }
    for (int i = 0; i < argc; i++) {
        if (strncmp(argv[i], "range=", 6) != 0 || parse_range(argv[i] + 6, &ranges[n_ranges]) != 0) {
            fprintf(stderr, "insn_ranges: bad argument '%s' (expected range=NAME:0xLO:0xHI)\n",
                    argv[i]);
            return -1;
        }
        n_ranges++;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
    qemu_plugin_register_atexit_cb(id, report, NULL);
    return 0;
}
