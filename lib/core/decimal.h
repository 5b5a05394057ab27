/* Fast, correctly rounded decimal conversion for the point reader; private. */
#ifndef FROND_DECIMAL_H
#define FROND_DECIMAL_H

/* Convert the token [p, end) when it is a plain decimal
 * ([+-]digits[.digits][(e|E)[+-]digits]) with at most 19 significant digits
 * and a decimal exponent in [-128, 127]: returns 1 and sets *v, rounded as
 * strtod rounds.  Returns 0 for anything else, which the caller hands to
 * strtod. */
int frond__parse_decimal(const char *p, const char *end, double *v);

#endif
