/*
 * A small FMI 2.0 Co-Simulation master in C, as a C tool drives an FMU: it reads the
 * unpacked FMU's modelDescription.xml (GUID, value references by name), dlopens
 * binaries/linux64/SelfRegulatedVessel.so (LoadLibrary of binaries/win64/...dll when built
 * for Windows with mingw), resolves every common and Co-Simulation
 * function, and runs a scripted simulation checking each status:
 *
 *   instantiate (wrong GUID refused), debug logging, setup, initialisation, inputs,
 *   variable communication steps, FMU state get/set/serialize/deserialize with bit-exact
 *   reruns, refused foreign/truncated state bytes, bad inputs with logged reasons, a log
 *   category switched off, input derivatives, cancelStep, reset to the exact initial
 *   state, two instances at once, terminate, free, dlclose.
 *
 * Usage: host <unpacked FMU directory> [--panic-probe]
 * Prints "LOG ..." for every logger callback, "RESULT key value" lines, "FAIL ..." for
 * each failed check, and "SUMMARY failures=N messages=M"; exits 0 only if all passed.
 * Run by tests/c_host.rs and, under valgrind, by scripts/memcheck.
 *
 * The FMI 2.0 types, the loading, the checks and the logger are in fmi2_host.h.
 */
#include "fmi2_host.h"

/* ---- the simulation ------------------------------------------------------------ */

#define MMHG 133.322 /* Pa */
enum { N_OUT = 5 };
static const char *const OUTPUT_NAMES[N_OUT] = {"q_in", "q_out", "a_mean", "d_inner_mean",
                                                "volume"};
static fmi2ValueReference out_vr[N_OUT], in_vr[2];

/* p_in ramps 60 -> 80 mmHg over 0.5 s; p_out = p_in - 1 mmHg. */
static void set_inputs(fmi2Component c, double t) {
    double p = (60.0 + 20.0 * (t < 0 ? 0 : t > 0.5 ? 1 : t / 0.5)) * MMHG;
    double v[2];
    v[0] = p;
    v[1] = p - MMHG;
    EXPECT(fmi.SetReal(c, in_vr, 2, v), fmi2OK);
}

/* Steps of the given sizes from t0; outputs after each step into `out`; returns the end. */
static double run(fmi2Component c, double t0, const double *h, int n, double *out) {
    double t = t0;
    int k;
    for (k = 0; k < n; k++) {
        set_inputs(c, t + h[k]);
        EXPECT(fmi.DoStep(c, t, h[k], fmi2True), fmi2OK);
        t += h[k];
        EXPECT(fmi.GetReal(c, out_vr, N_OUT, out + k * N_OUT), fmi2OK);
    }
    return t;
}

static void print_outputs(const char *label, const double *o) {
    int i;
    printf("RESULT %s", label);
    for (i = 0; i < N_OUT; i++) printf(" %s=%.17g", OUTPUT_NAMES[i], o[i]);
    printf("\n");
}

int main(int argc, char **argv) {
    char path[4096], resources[4200], guid[128];
    void *lib;
    size_t i;
    Env env, env2;
    fmi2Component c, c2;
    double initial[N_OUT], o[N_OUT], a[3 * N_OUT], b[3 * N_OUT], x;
    double t, t_saved;
    const double warmup[4] = {1e-3, 7e-3, 2.5e-2, 1e-4};
    const double tail[3] = {3e-3, 0.05, 0.2};
    fmi2FMUstate s = NULL, s2 = NULL, s3 = NULL;
    size_t size = 0;
    fmi2Byte *bytes;
    fmi2Boolean flag;
    int before;

    if (argc != 2 && !(argc == 3 && strcmp(argv[2], "--panic-probe") == 0)) {
        fprintf(stderr, "usage: %s <unpacked FMU directory>\n", argv[0]);
        return 2;
    }
    snprintf(path, sizeof path, "%s/modelDescription.xml", argv[1]);
    xml = read_file(path);
    if (!xml) {
        printf("FAIL: cannot read %s\n", path);
        return 2;
    }
    if (!attribute(strstr(xml, "<fmiModelDescription"), "guid", guid, sizeof guid)) {
        printf("FAIL: no guid in modelDescription.xml\n");
        return 2;
    }
    printf("RESULT guid %s\n", guid);
    for (i = 0; i < N_OUT; i++) out_vr[i] = vr(OUTPUT_NAMES[i]);
    in_vr[0] = vr("p_in");
    in_vr[1] = vr("p_out");

    lib = load_fmi2(argv[1], "SelfRegulatedVessel");
    if (!lib) return failures ? 1 : 2;
    CHECK(strcmp(fmi.GetVersion(), "2.0") == 0, "version %s", fmi.GetVersion());
    CHECK(strcmp(fmi.GetTypesPlatform(), "default") == 0, "platform %s",
          fmi.GetTypesPlatform());

    memset(&env, 0, sizeof env);
    if (argc == 3) {
        /* --panic-probe: a test build (feature panic-probe) whose fmi2SetDebugLogging
         * panics on the category "panicProbe"; the panic must be caught inside the FMU and
         * reported as fmi2Fatal with its message, and the instance still freed */
        fmi2CallbackFunctions functions = {logger, calloc, free, NULL, &env};
        fmi2String probe[1] = {"panicProbe"};
        snprintf(resources, sizeof resources, "file://%s/resources", argv[1]);
        c = fmi.Instantiate("probe", fmi2CoSimulation, guid, resources, &functions, fmi2False,
                            fmi2False);
        CHECK(c != NULL, "instantiation failed");
        if (!c) return 1;
        EXPECT(fmi.SetDebugLogging(c, fmi2True, 1, probe), fmi2Fatal);
        EXPECT_LOGGED(&env, fmi2Fatal, "panic probe");
        fmi.FreeInstance(c);
        printf("RESULT panic_caught %d\n", failures == 0);
        printf("SUMMARY failures=%d messages=%d\n", failures, env.messages);
        return failures ? 1 : 0;
    }
    {
        fmi2CallbackFunctions functions = {logger, calloc, free, NULL, &env};
        snprintf(resources, sizeof resources, "file://%s/resources", argv[1]);

        /* a wrong GUID is refused, with a reason */
        c = fmi.Instantiate("host", fmi2CoSimulation, "{not-this-fmu}", resources, &functions,
                            fmi2False, fmi2False);
        CHECK(c == NULL, "instantiated with a wrong GUID");
        EXPECT_LOGGED(&env, fmi2Error, "GUID");
        c = fmi.Instantiate("host", fmi2ModelExchange, guid, resources, &functions, fmi2False,
                            fmi2False);
        CHECK(c == NULL, "instantiated as Model Exchange");

        c = fmi.Instantiate("host", fmi2CoSimulation, guid, resources, &functions, fmi2False,
                            fmi2False);
        CHECK(c != NULL, "instantiation failed");
        if (!c) return 1;
    }
    EXPECT(fmi.SetDebugLogging(c, fmi2True, 0, NULL), fmi2OK);

    /* initialisation */
    EXPECT(fmi.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
    EXPECT(fmi.EnterInitializationMode(c), fmi2OK);
    set_inputs(c, 0.0);
    EXPECT(fmi.ExitInitializationMode(c), fmi2OK);
    EXPECT_LOGGED(&env, fmi2OK, "initialised");
    EXPECT(fmi.GetReal(c, out_vr, N_OUT, initial), fmi2OK);
    print_outputs("initial", initial);
    CHECK(initial[0] > 0 && initial[2] > 0, "flow and area positive");

    /* variable communication steps */
    {
        double w[4 * N_OUT];
        t = t_saved = run(c, 0.0, warmup, 4, w);
        print_outputs("after_warmup", w + 3 * N_OUT);
        EXPECT(fmi.GetRealStatus(c, fmi2LastSuccessfulTime, &x), fmi2OK);
        CHECK(fabs(x - t) < 1e-15, "last successful time %g, expected %g", x, t);
    }

    /* FMU state: save, run on, restore, rerun; serialize, deserialize, rerun */
    EXPECT(fmi.GetFMUstate(c, &s), fmi2OK);
    EXPECT(fmi.SerializedFMUstateSize(c, s, &size), fmi2OK);
    bytes = malloc(size);
    EXPECT(fmi.SerializeFMUstate(c, s, bytes, size), fmi2OK);
    printf("RESULT state_bytes %zu\n", size);
    run(c, t, tail, 3, a);
    print_outputs("run_on", a + 2 * N_OUT);
    EXPECT(fmi.SetFMUstate(c, s), fmi2OK);
    run(c, t, tail, 3, b);
    printf("RESULT restore_bitexact %d\n", memcmp(a, b, sizeof a) == 0);
    CHECK(memcmp(a, b, sizeof a) == 0, "rerun after fmi2SetFMUstate differs");
    EXPECT(fmi.DeSerializeFMUstate(c, bytes, size, &s2), fmi2OK);
    EXPECT(fmi.SetFMUstate(c, s2), fmi2OK);
    memset(b, 0, sizeof b);
    run(c, t, tail, 3, b);
    printf("RESULT deserialize_bitexact %d\n", memcmp(a, b, sizeof a) == 0);
    CHECK(memcmp(a, b, sizeof a) == 0, "rerun after fmi2DeSerializeFMUstate differs");
    t += tail[0] + tail[1] + tail[2];

    /* foreign, truncated or corrupted state bytes are refused */
    EXPECT(fmi.DeSerializeFMUstate(c, bytes, size - 1, &s3), fmi2Error);
    EXPECT_LOGGED(&env, fmi2Error, "fmi2DeSerializeFMUstate");
    {
        static const char foreign[] = "not an FMU state at all, just text";
        EXPECT(fmi.DeSerializeFMUstate(c, foreign, sizeof foreign - 1, &s3), fmi2Error);
    }
    bytes[size / 2] ^= 0x04;
    EXPECT(fmi.DeSerializeFMUstate(c, bytes, size, &s3), fmi2Error);
    CHECK(s3 == NULL, "a state object was made from bad bytes");

    /* bad input: refused with the variable and value named; the instance goes on */
    {
        fmi2ValueReference bad_vr = 1000000;
        double nan = NAN;
        EXPECT(fmi.SetReal(c, in_vr, 1, &nan), fmi2Error);
        EXPECT_LOGGED(&env, fmi2Error, "p_in", "NaN");
        x = 1.0;
        EXPECT(fmi.SetReal(c, &bad_vr, 1, &x), fmi2Error);
        EXPECT_LOGGED(&env, fmi2Error, "1000000");
        EXPECT(fmi.GetReal(c, NULL, 1, o), fmi2Error);
        EXPECT(fmi.DoStep(c, t + 1.0, 0.01, fmi2True), fmi2Error);
        EXPECT_LOGGED(&env, fmi2Error, "currentCommunicationPoint");
        EXPECT(fmi.DoStep(c, t, 0.0, fmi2True), fmi2Error);
        EXPECT(fmi.EnterInitializationMode(c), fmi2Error);
        EXPECT_LOGGED(&env, fmi2Error, "illegal call sequence");
        EXPECT(fmi.CancelStep(c), fmi2Error);
        EXPECT_LOGGED(&env, fmi2Error, "fmi2CancelStep");
    }

    /* log categories: unknown refused; logStatusError off silences errors */
    {
        fmi2String bogus[1] = {"logBogus"}, errors[1] = {"logStatusError"};
        double nan = NAN;
        EXPECT(fmi.SetDebugLogging(c, fmi2True, 1, bogus), fmi2Error);
        EXPECT_LOGGED(&env, fmi2Error, "logBogus");
        EXPECT(fmi.SetDebugLogging(c, fmi2False, 1, errors), fmi2OK);
        before = env.messages;
        EXPECT(fmi.SetReal(c, in_vr, 1, &nan), fmi2Error);
        CHECK(env.messages == before, "an error was logged with logStatusError off");
        printf("RESULT silenced %d\n", env.messages == before);
        EXPECT(fmi.SetDebugLogging(c, fmi2True, 1, errors), fmi2OK);
        EXPECT(fmi.SetReal(c, in_vr, 1, &nan), fmi2Error);
        CHECK(env.messages == before + 1, "logStatusError back on");
        CHECK(strcmp(env.last_category, "logStatusError") == 0, "category %s",
              env.last_category);
    }

    /* input derivatives: p_in follows its slope over the step */
    {
        fmi2Integer order = 1;
        double slope = 1000.0, p0, p1;
        EXPECT(fmi.GetReal(c, in_vr, 1, &p0), fmi2OK);
        EXPECT(fmi.SetRealInputDerivatives(c, in_vr, 1, &order, &slope), fmi2OK);
        EXPECT(fmi.DoStep(c, t, 0.01, fmi2True), fmi2OK);
        t += 0.01;
        EXPECT(fmi.GetReal(c, in_vr, 1, &p1), fmi2OK);
        CHECK(fabs(p1 - (p0 + 10.0)) < 1e-9, "p_in %g after a 1000 Pa/s ramp from %g", p1, p0);
        order = 2;
        EXPECT(fmi.SetRealInputDerivatives(c, in_vr, 1, &order, &slope), fmi2Error);
    }

    /* status */
    EXPECT(fmi.GetBooleanStatus(c, fmi2Terminated, &flag), fmi2OK);
    CHECK(flag == fmi2False, "the FMU asks to terminate");

    /* reset: back to the exact initial state */
    EXPECT(fmi.Reset(c), fmi2OK);
    EXPECT(fmi.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), fmi2OK);
    EXPECT(fmi.EnterInitializationMode(c), fmi2OK);
    set_inputs(c, 0.0);
    EXPECT(fmi.ExitInitializationMode(c), fmi2OK);
    EXPECT(fmi.GetReal(c, out_vr, N_OUT, o), fmi2OK);
    printf("RESULT reset_bitexact %d\n", memcmp(o, initial, sizeof o) == 0);
    CHECK(memcmp(o, initial, sizeof o) == 0, "outputs after reset differ from the initial");
    {
        double w[4 * N_OUT];
        run(c, 0.0, warmup, 4, w);
    }
    /* the state saved before the reset still restores the run */
    EXPECT(fmi.SetFMUstate(c, s), fmi2OK);
    memset(b, 0, sizeof b);
    run(c, t_saved, tail, 3, b);
    CHECK(memcmp(a, b, sizeof a) == 0, "rerun after reset + fmi2SetFMUstate differs");

    /* a second instance alongside */
    memset(&env2, 0, sizeof env2);
    {
        fmi2CallbackFunctions functions2 = {logger, calloc, free, NULL, &env2};
        double w[2 * N_OUT];
        const double h2[2] = {0.01, 0.02};
        c2 = fmi.Instantiate("second", fmi2CoSimulation, guid, resources, &functions2,
                             fmi2False, fmi2True);
        CHECK(c2 != NULL, "second instance");
        if (c2) {
            EXPECT(fmi.SetupExperiment(c2, fmi2False, 0.0, 0.0, fmi2True, 1.0), fmi2OK);
            EXPECT(fmi.EnterInitializationMode(c2), fmi2OK);
            EXPECT(fmi.ExitInitializationMode(c2), fmi2OK);
            run(c2, 0.0, h2, 2, w);
            EXPECT(fmi.DoStep(c2, 0.03, 2.0, fmi2True), fmi2Error);
            EXPECT_LOGGED(&env2, fmi2Error, "stopTime");
            EXPECT(fmi.Terminate(c2), fmi2OK);
            fmi.FreeInstance(c2);
        }
        CHECK(env2.messages > 0, "the second instance logs to its own environment");
    }

    /* terminate and free */
    EXPECT(fmi.Terminate(c), fmi2OK);
    EXPECT(fmi.GetReal(c, out_vr, N_OUT, o), fmi2OK);
    print_outputs("terminated", o);
    EXPECT(fmi.FreeFMUstate(c, &s), fmi2OK);
    EXPECT(fmi.FreeFMUstate(c, &s2), fmi2OK);
    EXPECT(fmi.FreeFMUstate(c, &s3), fmi2OK);
    CHECK(s == NULL && s2 == NULL, "freed states are set to NULL");
    fmi.FreeInstance(c);
    free(bytes);
    free((void *)xml);
    CHECK(dlclose(lib) == 0, "dlclose: %s", dlerror());

    printf("SUMMARY failures=%d messages=%d\n", failures, env.messages);
    return failures ? 1 : 0;
}
