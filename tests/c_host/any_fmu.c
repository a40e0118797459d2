/*
 * An FMI 2.0 Co-Simulation master in C for any packed FMU of this project (the vessel, the
 * Windkessel, the circulation, every network): what scripts/memcheck runs under valgrind
 * for each. It reads the unpacked FMU's modelDescription.xml (GUID, modelIdentifier, every
 * Real output), dlopens its binary, and with the default inputs and parameters:
 *
 *   instantiates (a wrong GUID refused), initialises, steps to the stop time reading every
 *   output (finite) after each step, saves the FMU state half way, serializes and
 *   deserializes it, reruns the second half from both copies bit for bit, resets and
 *   initialises again (the first step's outputs bit for bit), terminates and frees.
 *
 * Usage: any_fmu <unpacked FMU directory> <stop time> <step> [--no-reset]
 * (--no-reset: one initialisation only, for an FMU whose start is slow under valgrind)
 * Prints "LOG ..." for every logger callback, "RESULT key value" lines, "FAIL ..." for
 * each failed check, and "SUMMARY failures=N messages=M"; exits 0 only if all passed.
 */
#include "fmi2_host.h"

enum { MAX_OUT = 4096 };
static fmi2ValueReference out_vr[MAX_OUT];
static size_t n_out = 0;

/* Every Real output of modelDescription.xml. */
static void read_outputs(void) {
    char causality[32], value[32];
    const char *p, *next, *real;
    for (p = strstr(xml, "<ScalarVariable"); p && n_out < MAX_OUT; p = next) {
        next = strstr(p + 1, "<ScalarVariable");
        real = strstr(p, "<Real");
        if (attribute(p, "causality", causality, sizeof causality) &&
            strcmp(causality, "output") == 0 && real && (!next || real < next) &&
            attribute(p, "valueReference", value, sizeof value))
            out_vr[n_out++] = (fmi2ValueReference)strtoul(value, NULL, 10);
    }
}

/* n steps of h from t; the outputs after the last into `out`; all of them finite. */
static double run(fmi2Component c, double t, double h, long n, double *out) {
    long k;
    size_t i;
    for (k = 0; k < n; k++) {
        EXPECT(fmi.DoStep(c, t, h, fmi2True), fmi2OK);
        t += h;
        EXPECT(fmi.GetReal(c, out_vr, n_out, out), fmi2OK);
        for (i = 0; i < n_out; i++)
            CHECK(isfinite(out[i]), "output %u = %g at t = %g", out_vr[i], out[i], t);
    }
    return t;
}

static void init(fmi2Component c) {
    EXPECT(fmi.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
    EXPECT(fmi.EnterInitializationMode(c), fmi2OK);
    EXPECT(fmi.ExitInitializationMode(c), fmi2OK);
}

int main(int argc, char **argv) {
    char path[4400], dir[4096], resources[4400], guid[128], identifier[256];
    const char *cs;
    void *lib;
    Env env;
    fmi2Component c;
    double stop, h, t, t_half, *first, *a, *b, *d;
    long n, half;
    fmi2FMUstate s = NULL, s2 = NULL;
    size_t size = 0;
    fmi2Byte *bytes;

    if (argc != 4 && !(argc == 5 && strcmp(argv[4], "--no-reset") == 0)) {
        fprintf(stderr, "usage: %s <unpacked FMU directory> <stop time> <step> [--no-reset]\n",
                argv[0]);
        return 2;
    }
    /* the resources' URI needs the absolute path */
    if (!realpath(argv[1], dir)) {
        printf("FAIL: no folder %s\n", argv[1]);
        return 2;
    }
    stop = strtod(argv[2], NULL);
    h = strtod(argv[3], NULL);
    n = (long)(stop / h + 0.5);
    half = n / 2;
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    xml = read_file(path);
    cs = xml ? strstr(xml, "<CoSimulation") : NULL;
    if (!xml || !cs ||
        !attribute(strstr(xml, "<fmiModelDescription"), "guid", guid, sizeof guid) ||
        !attribute(cs, "modelIdentifier", identifier, sizeof identifier) || n < 2) {
        printf("FAIL: cannot read the GUID and modelIdentifier of %s (or n = %ld steps)\n", path,
               n);
        return 2;
    }
    read_outputs();
    printf("RESULT model %s\nRESULT outputs %zu\nRESULT steps %ld\n", identifier, n_out, n);
    lib = load_fmi2(dir, identifier);
    if (!lib) return failures ? 1 : 2;
    first = calloc(n_out, sizeof *first);
    a = calloc(n_out, sizeof *a);
    b = calloc(n_out, sizeof *b);
    d = calloc(n_out, sizeof *d);
    memset(&env, 0, sizeof env);
    fmi2CallbackFunctions functions = {logger, calloc, free, NULL, &env};
    snprintf(resources, sizeof resources, "file://%s/resources", dir);
    c = fmi.Instantiate("any", fmi2CoSimulation, "{not-this-fmu}", resources, &functions,
                        fmi2False, fmi2False);
    CHECK(c == NULL, "instantiated with a wrong GUID");
    if (c) fmi.FreeInstance(c);
    c = fmi.Instantiate("any", fmi2CoSimulation, guid, resources, &functions, fmi2False,
                        fmi2False);
    CHECK(c != NULL, "instantiation failed: %s", env.last);
    if (c) {
        init(c);
        run(c, 0.0, h, 1, first);
        t_half = run(c, h, h, half - 1, a);
        EXPECT(fmi.GetFMUstate(c, &s), fmi2OK);
        EXPECT(fmi.SerializedFMUstateSize(c, s, &size), fmi2OK);
        bytes = malloc(size);
        EXPECT(fmi.SerializeFMUstate(c, s, bytes, size), fmi2OK);
        EXPECT(fmi.DeSerializeFMUstate(c, bytes, size, &s2), fmi2OK);
        free(bytes);
        t = run(c, t_half, h, n - half, a);
        EXPECT(fmi.SetFMUstate(c, s), fmi2OK);
        run(c, t_half, h, n - half, b);
        printf("RESULT restore_bitexact %d\n", memcmp(a, b, n_out * sizeof *a) == 0);
        CHECK(memcmp(a, b, n_out * sizeof *a) == 0, "restored rerun differs");
        EXPECT(fmi.SetFMUstate(c, s2), fmi2OK);
        run(c, t_half, h, n - half, b);
        printf("RESULT deserialize_bitexact %d\n", memcmp(a, b, n_out * sizeof *a) == 0);
        CHECK(memcmp(a, b, n_out * sizeof *a) == 0, "deserialized rerun differs");
        EXPECT(fmi.FreeFMUstate(c, &s), fmi2OK);
        EXPECT(fmi.FreeFMUstate(c, &s2), fmi2OK);
        EXPECT(fmi.Terminate(c), fmi2OK);
        if (argc == 4) {
            EXPECT(fmi.Reset(c), fmi2OK);
            init(c);
            run(c, 0.0, h, 1, d);
            printf("RESULT reset_bitexact %d\n", memcmp(first, d, n_out * sizeof *d) == 0);
            CHECK(memcmp(first, d, n_out * sizeof *d) == 0, "first step after reset differs");
            EXPECT(fmi.Terminate(c), fmi2OK);
        }
        fmi.FreeInstance(c);
        printf("RESULT end_time %.17g\n", t);
    }
    free(first);
    free(a);
    free(b);
    free(d);
    free((void *)xml);
    CHECK(dlclose(lib) == 0, "dlclose failed");
    printf("SUMMARY failures=%d messages=%d\n", failures, env.messages);
    return failures ? 1 : 0;
}
