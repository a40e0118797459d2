/*
 * A small FMI 3.0 Co-Simulation master in C, as a C tool drives the FMI 3.0 FMU: it reads
 * the unpacked FMU's modelDescription.xml (instantiationToken, value references by
 * name), dlopens binaries/x86_64-linux/SelfRegulatedVessel.so, resolves the functions it
 * calls, and runs a scripted simulation checking each status:
 *
 *   instantiation (wrong token and Model Exchange refused), initialisation, inputs,
 *   steps with their out-arguments, scalar outputs and the per-node arrays in one call,
 *   a refused short buffer, FMU state get/set/serialize/deserialize with bit-exact
 *   reruns, Configuration Mode with another number of nodes, reset to the exact initial
 *   state, terminate, free, dlclose.
 *
 * Usage: host3 <unpacked FMU directory>
 * Prints "RESULT key value" lines, "FAIL ..." for each failed check and
 * "SUMMARY failures=N messages=M"; exits 0 only if all passed. Run by tests/c_host.rs
 * and, under valgrind, by scripts/memcheck. The FMI 3.0 types are declared here
 * (matching fmi3PlatformTypes.h and fmi3FunctionTypes.h).
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BINARY "binaries/x86_64-linux/SelfRegulatedVessel.so"

typedef void *fmi3Instance;
typedef void *fmi3InstanceEnvironment;
typedef void *fmi3FMUState;
typedef unsigned int fmi3ValueReference;
typedef int fmi3Status; /* fmi3OK = 0 ... fmi3Fatal = 4 */
typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment, fmi3Status, const char *,
                                       const char *);

static int failures = 0, messages = 0;

static void logger(fmi3InstanceEnvironment env, fmi3Status status, const char *category,
                   const char *message) {
    (void)env;
    messages++;
    printf("LOG %d %s %s\n", status, category, message);
}

#define CHECK(cond)                                                                        \
    do {                                                                                   \
        if (!(cond)) {                                                                     \
            printf("FAIL line %d: %s\n", __LINE__, #cond);                                 \
            failures++;                                                                    \
        }                                                                                  \
    } while (0)
#define EXPECT(call, status) CHECK((call) == (status))

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = calloc((size_t)n + 1, 1);
    if (text && fread(text, 1, (size_t)n, f) != (size_t)n) text[0] = 0;
    fclose(f);
    return text;
}

/* The value reference of `name` (name="..." valueReference="..."), or exit. */
static fmi3ValueReference vr_of(const char *xml, const char *name) {
    char key[96];
    snprintf(key, sizeof key, "name=\"%s\" valueReference=\"", name);
    const char *at = strstr(xml, key);
    if (!at) {
        printf("FAIL: no variable %s\n", name);
        exit(1);
    }
    return (fmi3ValueReference)strtoul(at + strlen(key), NULL, 10);
}

static void *lib;
static void *resolve(const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        printf("FAIL: %s is not exported\n", name);
        exit(1);
    }
    return f;
}
#define FN(type, name) type name = (type)resolve(#name)

typedef fmi3Instance (*InstantiateCS)(const char *, const char *, const char *, bool, bool,
                                      bool, bool, const fmi3ValueReference *, size_t,
                                      fmi3InstanceEnvironment, fmi3LogMessageCallback, void *);
typedef fmi3Instance (*InstantiateME)(const char *, const char *, const char *, bool, bool,
                                      fmi3InstanceEnvironment, fmi3LogMessageCallback);
typedef fmi3Status (*EnterInit)(fmi3Instance, bool, double, double, bool, double);
typedef fmi3Status (*Call)(fmi3Instance);
typedef void (*Free)(fmi3Instance);
typedef fmi3Status (*GetF64)(fmi3Instance, const fmi3ValueReference *, size_t, double *, size_t);
typedef fmi3Status (*SetF64)(fmi3Instance, const fmi3ValueReference *, size_t, const double *,
                             size_t);
typedef fmi3Status (*SetU64)(fmi3Instance, const fmi3ValueReference *, size_t, const uint64_t *,
                             size_t);
typedef fmi3Status (*DoStep)(fmi3Instance, double, double, bool, bool *, bool *, bool *, double *);
typedef fmi3Status (*GetState)(fmi3Instance, fmi3FMUState *);
typedef fmi3Status (*SetState)(fmi3Instance, fmi3FMUState);
typedef fmi3Status (*StateSize)(fmi3Instance, fmi3FMUState, size_t *);
typedef fmi3Status (*Serialize)(fmi3Instance, fmi3FMUState, uint8_t *, size_t);
typedef fmi3Status (*Deserialize)(fmi3Instance, const uint8_t *, size_t, fmi3FMUState *);

#define NODES 11
#define N_OUT (2 + 4 * NODES) /* q_in, d_inner_mean, the four arrays */

int main(int argc, char **argv) {
    if (argc < 2) {
        printf("usage: host3 <unpacked FMU directory>\n");
        return 2;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/modelDescription.xml", argv[1]);
    char *xml = read_file(path);
    if (!xml) {
        printf("FAIL: cannot read %s\n", path);
        return 1;
    }
    const char *t = strstr(xml, "instantiationToken=\"");
    char token[64] = {0};
    if (t) sscanf(t + strlen("instantiationToken=\""), "%63[^\"]", token);
    printf("RESULT token %s\n", token);
    snprintf(path, sizeof path, "%s/" BINARY, argv[1]);
    lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        printf("FAIL: dlopen: %s\n", dlerror());
        return 1;
    }
    FN(InstantiateCS, fmi3InstantiateCoSimulation);
    FN(InstantiateME, fmi3InstantiateModelExchange);
    FN(EnterInit, fmi3EnterInitializationMode);
    FN(Call, fmi3ExitInitializationMode);
    FN(Call, fmi3EnterConfigurationMode);
    FN(Call, fmi3ExitConfigurationMode);
    FN(Call, fmi3Terminate);
    FN(Call, fmi3Reset);
    FN(Free, fmi3FreeInstance);
    FN(GetF64, fmi3GetFloat64);
    FN(SetF64, fmi3SetFloat64);
    FN(SetU64, fmi3SetUInt64);
    FN(DoStep, fmi3DoStep);
    FN(GetState, fmi3GetFMUState);
    FN(SetState, fmi3SetFMUState);
    FN(GetState, fmi3FreeFMUState);
    FN(StateSize, fmi3SerializedFMUStateSize);
    FN(Serialize, fmi3SerializeFMUState);
    FN(Deserialize, fmi3DeserializeFMUState);

    const fmi3ValueReference ports[2] = {vr_of(xml, "p_in"), vr_of(xml, "p_out")};
    const fmi3ValueReference out[6] = {vr_of(xml, "q_in"),    vr_of(xml, "d_inner_mean"),
                                       vr_of(xml, "p_nodes"), vr_of(xml, "q_nodes"),
                                       vr_of(xml, "a_nodes"), vr_of(xml, "d_inner_nodes")};
    const fmi3ValueReference n_nodes = vr_of(xml, "n_nodes");
    free(xml);

    CHECK(fmi3InstantiateCoSimulation("bad", "{not-the-token}", NULL, false, false, false,
                                      false, NULL, 0, NULL, logger, NULL) == NULL);
    CHECK(fmi3InstantiateModelExchange("me", token, NULL, false, false, NULL, logger) == NULL);
    fmi3Instance a = fmi3InstantiateCoSimulation("a", token, NULL, false, false, false, false,
                                                 NULL, 0, NULL, logger, NULL);
    CHECK(a != NULL);
    if (!a) return 1;
    EXPECT(fmi3EnterInitializationMode(a, false, 0.0, 0.0, false, 0.0), 0);
    EXPECT(fmi3ExitInitializationMode(a), 0);
    double initial[N_OUT], o[N_OUT], again[N_OUT];
    EXPECT(fmi3GetFloat64(a, out, 6, initial, N_OUT), 0);
    EXPECT(fmi3GetFloat64(a, out, 6, o, N_OUT - 1), 3); /* a short buffer: fmi3Error */

    const double mmhg = 133.322, h = 0.01;
    double time = 0.0;
    for (int k = 0; k < 60; k++) {
        double p = (60.0 + 20.0 * ((time + h) / 0.5 < 1.0 ? (time + h) / 0.5 : 1.0)) * mmhg;
        double values[2] = {p, p - mmhg};
        EXPECT(fmi3SetFloat64(a, ports, 2, values, 2), 0);
        bool event = true, terminate = true, early = true;
        double last = -1.0;
        EXPECT(fmi3DoStep(a, time, h, true, &event, &terminate, &early, &last), 0);
        CHECK(!event && !terminate && !early);
        time += h;
        CHECK(last == time);
    }
    EXPECT(fmi3GetFloat64(a, out, 6, o, N_OUT), 0);
    printf("RESULT q_in %.17g\n", o[0]);
    CHECK(o[0] > 1.05 * initial[0]);
    CHECK(o[2] == 80.0 * mmhg); /* p_nodes[0] is the inlet pressure */

    /* FMU state: restored in place and deserialized, the same steps give the same bits */
    fmi3FMUState s = NULL, back = NULL;
    EXPECT(fmi3GetFMUState(a, &s), 0);
    for (int k = 0; k < 10; k++) {
        bool e, tt, er;
        double last;
        EXPECT(fmi3DoStep(a, time + k * h, h, false, &e, &tt, &er, &last), 0);
    }
    EXPECT(fmi3GetFloat64(a, out, 6, o, N_OUT), 0);
    size_t size = 0;
    EXPECT(fmi3SerializedFMUStateSize(a, s, &size), 0);
    uint8_t *bytes = malloc(size);
    EXPECT(fmi3SerializeFMUState(a, s, bytes, size), 0);
    EXPECT(fmi3SerializeFMUState(a, s, bytes, size - 1), 3);
    printf("RESULT state_bytes %zu\n", size);
    for (int round = 0; round < 2; round++) {
        if (round == 0) {
            EXPECT(fmi3SetFMUState(a, s), 0);
        } else {
            EXPECT(fmi3DeserializeFMUState(a, bytes, size, &back), 0);
            EXPECT(fmi3SetFMUState(a, back), 0);
        }
        for (int k = 0; k < 10; k++) {
            bool e, tt, er;
            double last;
            EXPECT(fmi3DoStep(a, time + k * h, h, false, &e, &tt, &er, &last), 0);
        }
        EXPECT(fmi3GetFloat64(a, out, 6, again, N_OUT), 0);
        printf("RESULT %s_bitexact %d\n", round ? "deserialize" : "restore",
               memcmp(o, again, sizeof o) == 0);
        CHECK(memcmp(o, again, sizeof o) == 0);
    }
    EXPECT(fmi3DeserializeFMUState(a, bytes, size / 2, &back), 3); /* truncated */
    free(bytes);
    EXPECT(fmi3FreeFMUState(a, &s), 0);
    EXPECT(fmi3FreeFMUState(a, &back), 0);
    CHECK(s == NULL && back == NULL);

    /* another number of nodes through Configuration Mode */
    fmi3Instance b = fmi3InstantiateCoSimulation("b", token, NULL, false, false, false, false,
                                                 NULL, 0, NULL, logger, NULL);
    CHECK(b != NULL);
    if (b) {
        const uint64_t twenty_one = 21;
        EXPECT(fmi3EnterConfigurationMode(b), 0);
        EXPECT(fmi3SetUInt64(b, &n_nodes, 1, &twenty_one, 1), 0);
        EXPECT(fmi3ExitConfigurationMode(b), 0);
        EXPECT(fmi3EnterInitializationMode(b, false, 0.0, 0.0, false, 0.0), 0);
        EXPECT(fmi3ExitInitializationMode(b), 0);
        double p[21];
        EXPECT(fmi3GetFloat64(b, &out[2], 1, p, 21), 0);
        CHECK(p[0] == 60.0 * mmhg && p[20] < p[0]);
        EXPECT(fmi3SetUInt64(b, &n_nodes, 1, &twenty_one, 1), 3); /* fixed by now */
        EXPECT(fmi3Terminate(b), 0);
        fmi3FreeInstance(b);
    }

    /* reset: the exact initial state again */
    EXPECT(fmi3Reset(a), 0);
    EXPECT(fmi3EnterInitializationMode(a, false, 0.0, 0.0, false, 0.0), 0);
    EXPECT(fmi3ExitInitializationMode(a), 0);
    EXPECT(fmi3GetFloat64(a, out, 6, o, N_OUT), 0);
    printf("RESULT reset_bitexact %d\n", memcmp(o, initial, sizeof o) == 0);
    CHECK(memcmp(o, initial, sizeof o) == 0);
    EXPECT(fmi3Terminate(a), 0);
    fmi3FreeInstance(a);
    fmi3FreeInstance(NULL);
    CHECK(dlclose(lib) == 0);
    printf("SUMMARY failures=%d messages=%d\n", failures, messages);
    return failures == 0 ? 0 : 1;
}
