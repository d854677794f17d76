/* cloud_math.h — the constants every part shares, once. */
#ifndef CLOUD_MATH_H
#define CLOUD_MATH_H

#define CLOUD_PI 3.14159265358979323846

#endif
