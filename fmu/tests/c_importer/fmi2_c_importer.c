/* A minimal, independent FMI 2.0 Co-Simulation importer in C (test fixture of fmu/tests/c_importer.rs).
 *
 * Usage: fmi2_c_importer LIBRARY GUID STEPS [set:VR=VALUE ...] [get:VR ...]
 *
 * Loads LIBRARY with dlopen, resolves all 34 fmi2 functions, checks that a wrong GUID gives
 * NULL, then runs STEPS steps of 1 ms with the inputs held, saving and serializing the FMU
 * state half-way. Prints "final VR VALUE" after the run and "replay VR VALUE" after restoring
 * the deserialized state and running the second half again. Messages go through a real
 * variadic logger (vsnprintf) and are printed as "log STATUS CATEGORY INSTANCE: MESSAGE".
 */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef char fmi2Byte;
typedef int fmi2Status; /* 0 OK, 3 Error */

typedef struct {
    void (*logger)(void *, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

static void logger(void *env, fmi2String instance, fmi2Status status, fmi2String category, fmi2String format, ...) {
    char buffer[4096];
    va_list args;
    va_start(args, format);
    vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    printf("log %d %s %s: %s\n", status, category ? category : "(null)", instance ? instance : "(null)", buffer);
    (void)env;
}

static const char *names[34] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate", "fmi2FreeInstance",
    "fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset",
    "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
    "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus",
    "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus", "fmi2GetStringStatus",
};

#define CHECK(call)                                                   \
    do {                                                              \
        fmi2Status s_ = (call);                                       \
        if (s_ != 0) {                                                \
            printf("error %s returned %d\n", #call, s_);              \
            return 1;                                                 \
        }                                                             \
    } while (0)

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: %s LIBRARY GUID STEPS [set:VR=VALUE ...] [get:VR ...]\n", argv[0]);
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        printf("error dlopen %s\n", dlerror());
        return 1;
    }
    void *f[34];
    for (int i = 0; i < 34; i++) {
        f[i] = dlsym(lib, names[i]);
        if (!f[i]) {
            printf("error missing %s\n", names[i]);
            return 1;
        }
    }
    fmi2String (*getVersion)(void) = (fmi2String (*)(void))f[1];
    fmi2Component (*instantiate)(fmi2String, int, fmi2String, fmi2String, const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean) = f[3];
    void (*freeInstance)(fmi2Component) = f[4];
    fmi2Status (*setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) = f[5];
    fmi2Status (*enterInit)(fmi2Component) = f[6];
    fmi2Status (*exitInit)(fmi2Component) = f[7];
    fmi2Status (*terminate)(fmi2Component) = f[8];
    fmi2Status (*getReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *) = f[10];
    fmi2Status (*setReal)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *) = f[14];
    fmi2Status (*getState)(fmi2Component, fmi2FMUstate *) = f[18];
    fmi2Status (*setState)(fmi2Component, fmi2FMUstate) = f[19];
    fmi2Status (*freeState)(fmi2Component, fmi2FMUstate *) = f[20];
    fmi2Status (*stateSize)(fmi2Component, fmi2FMUstate, size_t *) = f[21];
    fmi2Status (*serialize)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t) = f[22];
    fmi2Status (*deserialize)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *) = f[23];
    fmi2Status (*doStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) = f[27];

    printf("version %s\n", getVersion());
    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    if (instantiate("c%s%d", 1, "{bad%s%n}", NULL, &callbacks, 0, 0) != NULL) {
        printf("error wrong GUID accepted\n");
        return 1;
    }
    fmi2Component c = instantiate("c_importer", 1, argv[2], "file:///tmp/", &callbacks, 0, 0);
    if (!c) {
        printf("error instantiate returned NULL\n");
        return 1;
    }
    int steps = atoi(argv[3]);
    fmi2ValueReference set_vr[64], get_vr[64];
    fmi2Real set_value[64], got[64];
    size_t n_set = 0, n_get = 0;
    for (int i = 4; i < argc; i++) {
        unsigned vr;
        double value;
        if (sscanf(argv[i], "set:%u=%lf", &vr, &value) == 2 && n_set < 64) {
            set_vr[n_set] = vr;
            set_value[n_set++] = value;
        } else if (sscanf(argv[i], "get:%u", &vr) == 1 && n_get < 64) {
            get_vr[n_get++] = vr;
        }
    }
    CHECK(setup(c, 0, 0.0, 0.0, 0, 0.0));
    CHECK(enterInit(c));
    CHECK(exitInit(c));
    const double h = 0.001;
    int half = steps / 2;
    fmi2FMUstate state = NULL;
    fmi2Byte *bytes = NULL;
    size_t size = 0;
    for (int k = 0; k < steps; k++) {
        if (k == half) {
            CHECK(getState(c, &state));
            CHECK(stateSize(c, state, &size));
            bytes = malloc(size);
            CHECK(serialize(c, state, bytes, size));
            CHECK(freeState(c, &state));
        }
        CHECK(setReal(c, set_vr, n_set, set_value));
        CHECK(doStep(c, k * h, h, 1));
    }
    CHECK(getReal(c, get_vr, n_get, got));
    for (size_t i = 0; i < n_get; i++) printf("final %u %.17g\n", get_vr[i], got[i]);
    CHECK(deserialize(c, bytes, size, &state));
    CHECK(setState(c, state));
    for (int k = half; k < steps; k++) {
        CHECK(setReal(c, set_vr, n_set, set_value));
        CHECK(doStep(c, k * h, h, 1));
    }
    CHECK(getReal(c, get_vr, n_get, got));
    for (size_t i = 0; i < n_get; i++) printf("replay %u %.17g\n", get_vr[i], got[i]);
    CHECK(freeState(c, &state));
    free(bytes);
    CHECK(terminate(c));
    freeInstance(c);
    dlclose(lib);
    printf("done\n");
    return 0;
}
