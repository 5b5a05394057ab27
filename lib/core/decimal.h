/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Fast, correctly rounded decimal conversion for the point reader, and
 * shortest round-trip output; private. */
#ifndef FROND_DECIMAL_H
#define FROND_DECIMAL_H

/* Convert the token [p, end) when it is a plain decimal
 * ([+-]digits[.digits][(e|E)[+-]digits]) with at most 19 significant digits
 * and a decimal exponent in [-128, 127]: returns 1 and sets *v, rounded as
 * strtod rounds.  Returns 0 for anything else, which the caller hands to
 * strtod. */
int frond__parse_decimal(const char *p, const char *end, double *v);

/* The same for the number at the start of [p, end), which may go on: 1, *v
 * and *stop (the first byte after the number, which the caller checks is a
 * separator); 0 when no such number starts at p.  A token that
 * frond__parse_decimal takes is always taken whole here, with the same
 * value. */
int frond__scan_decimal(const char *p, const char *end, double *v, const char **stop);

#include <stddef.h>
#include <stdint.h>

/* d in decimal at s (at most 20 characters, no terminator); returns the length. */
size_t frond__put_uint(char *s, uint64_t d);

/* v at s with the fewest significant digits (15, 16 or 17; fewer when
 * trailing zeros drop) that read back as v, "nan", "inf" or "-inf"; at
 * most 25 characters, no terminator, never a decimal comma.  Returns the
 * length. */
size_t frond__format_shortest(char *s, double v);

#endif
