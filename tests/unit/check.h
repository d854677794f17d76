/* check.h — the few assertions the unit tests need.
 *
 * A failed CHECK prints where and what, counts the failure and carries on, so one run
 * shows every broken case; CHECK_DONE() turns the count into the exit status CTest reads.
 */
#ifndef CLOUD_TEST_CHECK_H
#define CLOUD_TEST_CHECK_H

#include <math.h>
#include <stdio.h>
#include <string.h>

static int check_failures = 0;

#define CHECK(cond)                                                                   \
    do {                                                                              \
        if (!(cond)) {                                                                \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond);  \
            check_failures++;                                                         \
        }                                                                             \
    } while (0)

#define CHECK_NEAR(actual, expected, tolerance)                                       \
    do {                                                                              \
        double check_a_ = (double)(actual), check_e_ = (double)(expected);            \
        if (!(fabs(check_a_ - check_e_) <= (double)(tolerance))) {                    \
            fprintf(stderr, "%s:%d: check failed: %s = %.10g, expected %.10g ± %g\n", \
                    __FILE__, __LINE__, #actual, check_a_, check_e_,                  \
                    (double)(tolerance));                                             \
            check_failures++;                                                         \
        }                                                                             \
    } while (0)

#define CHECK_STR(actual, expected)                                                   \
    do {                                                                              \
        const char *check_a_ = (actual), *check_e_ = (expected);                      \
        if (strcmp(check_a_, check_e_) != 0) {                                        \
            fprintf(stderr, "%s:%d: check failed: %s\n   got: %s\n  want: %s\n",      \
                    __FILE__, __LINE__, #actual, check_a_, check_e_);                 \
            check_failures++;                                                         \
        }                                                                             \
    } while (0)

#define CHECK_DONE()                                                                  \
    do {                                                                              \
        if (check_failures)                                                           \
            fprintf(stderr, "%d check(s) failed\n", check_failures);                  \
        return check_failures ? 1 : 0;                                                \
    } while (0)

#endif
