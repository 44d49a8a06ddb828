/* stages/stages.h: the ports and run function of every built-in stage, for the table in
 * stages/registry.c.  Each stage file defines <name>_inputs, <name>_outputs, <name>_run. */
#ifndef UF_STAGES_STAGES_H
#define UF_STAGES_STAGES_H

#include "engine/stage.h"

#define UF_DECLARE_STAGE(name)                 \
    extern const uf_port name##_inputs[];      \
    extern const uf_port name##_outputs[];     \
    int name##_run(uf_stage_ctx *sc, uf_error *err)

/* keep sorted */

#endif
