/* A tiny hand-written FMI 2.0 Co-Simulation FMU used only to test crate::master.
 * Compiled by tests/master_import.rs against the official headers (not copied here),
 * so the compiler also checks every signature.
 *
 * Model: y' = k * u (Euler per step), n counts steps; label and the resource
 * location received by fmi2Instantiate are readable as Strings. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

#define GUID "{kafo-master-test-0001}"
enum { VR_K = 0, VR_U = 1, VR_Y = 2, VR_N = 3, VR_FLAG = 4, VR_LABEL = 5, VR_RES = 6 };

/* Live instances, so a test can check that each one is freed exactly once. */
static int live_instances = 0;
FMI2_Export int testfmu_live_instances(void) { return __atomic_load_n(&live_instances, __ATOMIC_SEQ_CST); }

typedef struct {
    double k, u, y, time;
    int n, flag;
    char label[64];
} State;

typedef struct {
    State s;
    char *name;
    char *resources;
    int logging;
    int initializing;
    const fmi2CallbackFunctions *cb;
} Comp;

static void logf_(Comp *c, fmi2Status st, const char *cat, const char *msg) {
    if (c->cb && c->cb->logger) c->cb->logger(c->cb->componentEnvironment, c->name, st, cat, "%s", msg);
}

static char *dup(const fmi2CallbackFunctions *cb, const char *s) {
    size_t n = strlen(s) + 1;
    char *p = (char *)cb->allocateMemory(n, 1);
    if (p) memcpy(p, s, n);
    return p;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    Comp *comp = (Comp *)c;
    comp->logging = on;
    /* Echo categories through the variadic logger: long names exercise the shim's
     * heap path. */
    for (size_t i = 0; i < n; i++)
        comp->cb->logger(comp->cb->componentEnvironment, comp->name, fmi2OK, "logAll",
                         "enabled category '%s' (%d of %d)", cats[i], (int)i + 1, (int)n);
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    (void)visible;
    if (!cb || !cb->logger || !cb->allocateMemory || !cb->freeMemory) return NULL;
    if (!name) name = "?";
    if (type != fmi2CoSimulation) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError", "fmuType %d is not CoSimulation", (int)type);
        return NULL;
    }
    if (!guid || strcmp(guid, GUID) != 0) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                   "wrong GUID '%s', expected '%s'", guid ? guid : "(null)", GUID);
        return NULL;
    }
    Comp *c = (Comp *)cb->allocateMemory(1, sizeof(Comp));
    if (!c) return NULL;
    __atomic_add_fetch(&live_instances, 1, __ATOMIC_SEQ_CST);
    c->cb = cb;
    c->name = dup(cb, name);
    c->resources = dup(cb, res ? res : "");
    c->logging = logging;
    c->s.k = 2.0;
    c->s.u = 1.0;
    strcpy(c->s.label, "start");
    return c;
}

void fmi2FreeInstance(fmi2Component comp) {
    Comp *c = (Comp *)comp;
    if (!c) return;
    if (__atomic_sub_fetch(&live_instances, 1, __ATOMIC_SEQ_CST) < 0) abort(); /* double free */
    const fmi2CallbackFunctions *cb = c->cb;
    if (c->logging) logf_(c, fmi2OK, "logAll", "freeing");
    cb->freeMemory(c->name);
    cb->freeMemory(c->resources);
    cb->freeMemory(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real start,
                               fmi2Boolean sd, fmi2Real stop) {
    (void)td; (void)tol; (void)sd; (void)stop;
    ((Comp *)c)->s.time = start;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { ((Comp *)c)->initializing = 1; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { ((Comp *)c)->initializing = 0; return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { ((Comp *)c)->s.y = 0; ((Comp *)c)->s.n = 0; return fmi2OK; }

static fmi2Status bad_vr(Comp *c, fmi2ValueReference vr) {
    char buf[80];
    snprintf(buf, sizeof buf, "unknown value reference %u", vr);
    logf_(c, fmi2Error, "logStatusError", buf);
    return fmi2Error;
}

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Comp *c = (Comp *)comp;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case VR_K: v[i] = c->s.k; break;
        case VR_U: v[i] = c->s.u; break;
        case VR_Y: v[i] = c->s.y; break;
        default: return bad_vr(c, vr[i]);
        }
    }
    return fmi2OK;
}
/* The getter of a type with a single variable: value reference VR, held in c->s.FIELD. */
#define GET_SINGLE(NAME, TYPE, VR, FIELD)                                                   \
    fmi2Status NAME(fmi2Component comp, const fmi2ValueReference vr[], size_t n, TYPE v[]) { \
        Comp *c = (Comp *)comp;                                                             \
        for (size_t i = 0; i < n; i++) {                                                    \
            if (vr[i] != VR) return bad_vr(c, vr[i]);                                       \
            v[i] = c->s.FIELD;                                                              \
        }                                                                                   \
        return fmi2OK;                                                                      \
    }
GET_SINGLE(fmi2GetInteger, fmi2Integer, VR_N, n)
GET_SINGLE(fmi2GetBoolean, fmi2Boolean, VR_FLAG, flag)
fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    Comp *c = (Comp *)comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == VR_LABEL) v[i] = c->s.label;
        else if (vr[i] == VR_RES) v[i] = c->resources;
        else return bad_vr(c, vr[i]);
    }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Comp *c = (Comp *)comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == VR_K) c->s.k = v[i];
        else if (vr[i] == VR_U) c->s.u = v[i];
        else return bad_vr(c, vr[i]);
    }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    (void)v;
    return n ? bad_vr((Comp *)comp, vr[0]) : fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    Comp *c = (Comp *)comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_FLAG) return bad_vr(c, vr[i]);
        c->s.flag = v[i] != fmi2False;
    }
    return fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    Comp *c = (Comp *)comp;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != VR_LABEL) return bad_vr(c, vr[i]);
        if (!v[i]) { logf_(c, fmi2Error, "logStatusError", "NULL string"); return fmi2Error; }
        snprintf(c->s.label, sizeof c->s.label, "%s", v[i]);
    }
    return fmi2OK;
}

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *st) {
    Comp *c = (Comp *)comp;
    if (!*st) *st = c->cb->allocateMemory(1, sizeof(State));
    if (!*st) return fmi2Error;
    memcpy(*st, &c->s, sizeof(State));
    return fmi2OK;
}
fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate st) {
    if (!st) return fmi2Error;
    memcpy(&((Comp *)comp)->s, st, sizeof(State));
    return fmi2OK;
}
fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *st) {
    if (st && *st) { ((Comp *)comp)->cb->freeMemory(*st); *st = NULL; }
    return fmi2OK;
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate st, size_t *size) {
    (void)c; (void)st;
    *size = sizeof(State);
    return fmi2OK;
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate st, fmi2Byte out[], size_t size) {
    (void)c;
    if (size != sizeof(State)) return fmi2Error;
    memcpy(out, st, size);
    return fmi2OK;
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte in[], size_t size, fmi2FMUstate *st) {
    if (size != sizeof(State)) return fmi2Error;
    if (!*st) *st = ((Comp *)comp)->cb->allocateMemory(1, sizeof(State));
    if (!*st) return fmi2Error;
    memcpy(*st, in, size);
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference k[], size_t nk, const fmi2Real dk[],
                                        fmi2Real du[]) {
    (void)c; (void)u; (void)nu; (void)k; (void)nk; (void)dk; (void)du;
    return fmi2Error;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer o[], const fmi2Real v[]) {
    (void)c; (void)vr; (void)n; (void)o; (void)v;
    return fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer o[], fmi2Real v[]) {
    (void)c; (void)vr; (void)n; (void)o; (void)v;
    return fmi2Error;
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    Comp *c = (Comp *)comp;
    (void)noSetPrior;
    if (h <= 0) {
        logf_(c, fmi2Error, "logStatusError", "non-positive step");
        return fmi2Error;
    }
    (void)t;
    c->s.y += c->s.k * c->s.u * h;
    c->s.n += 1;
    c->s.time = t + h;
    if (c->logging && c->cb->logger)
        c->cb->logger(c->cb->componentEnvironment, c->name, fmi2OK, "logAll", "%s %d", "step", c->s.n);
    return fmi2OK;
}

#ifndef OMIT_CANCEL_STEP
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
#endif

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v) {
    (void)c; (void)k; *v = fmi2OK; return fmi2OK;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) {
    if (k != fmi2LastSuccessfulTime) return fmi2Discard;
    *v = ((Comp *)c)->s.time;
    return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v) {
    (void)c; (void)k; (void)v; return fmi2Discard;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) {
    (void)c;
    if (k != fmi2Terminated) return fmi2Discard;
    *v = fmi2False;
    return fmi2OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v) {
    (void)c; (void)k; (void)v; return fmi2Discard;
}
