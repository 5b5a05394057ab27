/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond: scattered-data interpolation and PDEs on scattered nodes.
 * The umbrella header: include this one. */
#ifndef FROND_H
#define FROND_H

#include <frond/version.h>
#include <frond/core.h>
#include <frond/points.h>
#include <frond/kernel.h>
#include <frond/solver.h>
#include <frond/settings.h>
#include <frond/shape.h>
#include <frond/rbf.h>
#include <frond/mesh.h>
#include <frond/ct.h>
#include <frond/gradient.h>
#include <frond/interp.h>
#include <frond/testfun.h>
#include <frond/scan.h>
#include <frond/picture.h>
#include <frond/qmesh.h>
#include <frond/synth.h>
#include <frond/droplet.h>
#include <frond/leaf.h>
#include <frond/nodes.h>
#include <frond/rbffd.h>
#include <frond/pde.h>

#endif
