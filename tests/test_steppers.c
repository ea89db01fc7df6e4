/* The table of integrators (src/core/run.c): every integrator of HS_INTEGRATOR_LIST has a
 * stepper, under its own name, that can run; a value outside the list has none, and the run
 * options' check refuses it by name. */
#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "run_impl.h"

int main(void)
{
    ht t = {0, 0};
    for (int i = 0; i < HS_INTEGRATOR_COUNT; i++) {
        const hs_integrator g = (hs_integrator)i;
        const hsi_stepper *s = hsi_stepper_of(g);
        ht_check(&t, s != NULL && s->run != NULL, "integrator %s has a stepper that runs", hs_integrator_name(g));
        ht_check(&t, s != NULL && s->name != NULL && strcmp(s->name, hs_integrator_name(g)) == 0,
                 "the stepper of %s carries its name (%s)", hs_integrator_name(g), s && s->name ? s->name : "none");
    }
    ht_check(&t, hsi_stepper_of(HS_INTEGRATOR_COUNT) == NULL && hsi_stepper_of((hs_integrator)-1) == NULL,
             "a value outside the list has no stepper");
    hs_params p = hs_params_steel_default();
    hs_nondim nd;
    char msg[256];
    hs_params_nondim(&p, &nd, msg, sizeof msg);
    const hs_model_options mo = hs_model_options_default();
    hs_run_options o = hs_run_options_default();
    o.integrator = HS_INTEGRATOR_COUNT;
    const char *field = NULL;
    const int s = hs_run_options_check(&o, &nd, &mo, &field, msg, sizeof msg);
    ht_check(&t, s == HS_EINVAL && field && strcmp(field, "integrator") == 0,
             "the run options' check refuses an integrator outside the list, naming the field: %s", msg);
    return ht_finish(&t, "steppers");
}
