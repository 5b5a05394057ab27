/* k-nearest-neighbour queries over a fixed point set: a bucket grid searched
 * in growing square rings.  Private to libfrond. */
#ifndef FROND_KNN_H
#define FROND_KNN_H

#include "frond/core.h"

typedef struct frond__knn frond__knn;

/* Index n sites (xy must outlive the index). */
frond_status frond__knn_create(frond__knn **out, frond_index n, const double *xy,
                               frond_error *err);
void frond__knn_destroy(frond__knn **g);

/* The k nearest sites to (x, y), nearest first, in idx[0..] (and squared
 * distances in d2 when not NULL); returns how many were found (min(k, n)).
 * k <= FROND__KNN_MAX.  Thread-safe. */
#define FROND__KNN_MAX 64
int frond__knn_query(const frond__knn *g, double x, double y, int k, frond_index *idx,
                     double *d2);

#endif
