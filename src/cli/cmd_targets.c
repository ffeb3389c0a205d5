/* grecosim targets: the built-in targets, their parameters and defaults. */
#include <stdio.h>

#include "cli.h"
#include "grecosim/targets.h"

static cli_opt targets_opts[] = {{NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_targets = {"targets",
                           "",
                           "the built-in targets, their parameters and defaults",
                           "List the built-in targets with their parameters (metres) and defaults.\n"
                           "Use them as --target NAME[:key=value,...]; every target but almond also takes\n"
                           "repr=mesh|nurbs (the exact NURBS model, tessellated to the same chord), and\n"
                           "every target takes the placement keys cx,cy,cz (m) and rx,ry,rz (degrees).",
                           targets_opts,
                           cmd_targets};

int cmd_targets(cli_cmd *cmd)
{
    const gs_target_info *t;
    (void)cmd;
    for (t = gs_targets_list(); t->name; t++) {
        const gs_target_param *p;
        printf("%s\n    %s\n", t->name, t->help);
        for (p = t->params; p && p->key; p++)
            printf("    %-8s %-12s %s\n", p->key, p->def, p->help);
    }
    printf("every target but almond also takes repr=mesh|nurbs (default mesh: the analytic tessellation; nurbs:\n"
           "its exact NURBS model, tessellated to the same chord; box, double-ogive, cone-sphere and\n"
           "cone-sphere-gap exist only as NURBS)\n"
           "every target takes the placement keys cx, cy, cz (translation, m) and rx, ry, rz (rotations in\n"
           "degrees about x, then y, then z, applied before the translation)\n");
    return 0;
}
