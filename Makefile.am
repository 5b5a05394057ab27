# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
ACLOCAL_AMFLAGS = -I m4
# $(top_builddir)/lib: configure writes lib/frond/version.h there
AM_CPPFLAGS = -I$(top_srcdir)/lib -I$(top_builddir)/lib -I$(top_builddir)
AM_CFLAGS = $(FROND_CFLAGS) $(OPENMP_CFLAGS)
AM_LDFLAGS = $(FROND_LDFLAGS)

LEAF_SOURCES = lib/leaf/leaf_impl.h lib/leaf/leaf.c lib/leaf/clean.c lib/leaf/margin.c lib/leaf/petiole.c lib/leaf/geodesic.c lib/leaf/flatten.c lib/leaf/frame.c \
	lib/leaf/outline.c lib/leaf/nodes.c lib/leaf/smooth.c lib/leaf/score.c lib/leaf/distance.c lib/leaf/display.c \
	lib/leaf/output.c

# PDEs on scattered nodes: domains and node sets, RBF-FD weights, the Poisson solver
PDE_SOURCES = lib/pde/domain_impl.h lib/pde/domain.c lib/pde/polygon_simple.h \
	lib/pde/polygon_simple.c lib/pde/nodes_impl.h lib/pde/boundary.c lib/pde/front.c \
	lib/pde/relax.c lib/pde/polish.c lib/pde/holes.c lib/pde/nodes.c lib/pde/mesh_ratio.c \
	lib/pde/weights.c \
	lib/pde/pde_impl.h lib/pde/exact.c lib/pde/pde.c lib/pde/kansa.c lib/pde/rbffd.c \
	lib/pde/ghosts.h lib/pde/ghosts.c lib/pde/output.c

# ---- the library ------------------------------------------------------------
SPARSE_SOURCES =
if HAVE_PETSC
SPARSE_SOURCES += lib/solver/petsc_loader.c
PETSC_BACKEND_SOURCES = lib/solver/petsc_impl.h lib/solver/petsc_runtime.c \
	lib/solver/petsc_layout.c lib/solver/petsc.c
if PETSC_MODULE
# the back end as a module, loaded by petsc_loader.c on first use
pkglib_LTLIBRARIES = lib/frond-petsc.la
lib_frond_petsc_la_SOURCES = $(PETSC_BACKEND_SOURCES)
lib_frond_petsc_la_CFLAGS = $(AM_CFLAGS) $(PETSC_CFLAGS)
lib_frond_petsc_la_LIBADD = lib/libfrond.la $(PETSC_LIBS)
lib_frond_petsc_la_LDFLAGS = $(AM_LDFLAGS) -module -avoid-version -shared
else
# static-only builds (the sanitizer build): linked into libfrond (configure then
# puts $(PETSC_LIBS) into $(FROND_DEP_LIBS))
SPARSE_SOURCES += $(PETSC_BACKEND_SOURCES)
endif
endif
if HAVE_CHOLMOD
SPARSE_SOURCES += lib/solver/cholmod.c
endif
if HAVE_UMFPACK
SPARSE_SOURCES += lib/solver/umfpack.c
endif
lib_LTLIBRARIES = lib/libfrond.la
include_HEADERS = lib/frond.h
frondincludedir = $(includedir)/frond
frondinclude_HEADERS = \
	lib/frond/core.h lib/frond/points.h lib/frond/kernel.h \
	lib/frond/solver.h lib/frond/settings.h lib/frond/shape.h lib/frond/rbf.h lib/frond/mesh.h \
	lib/frond/ct.h lib/frond/gradient.h lib/frond/interp.h lib/frond/testfun.h \
	lib/frond/scan.h lib/frond/picture.h lib/frond/qmesh.h lib/frond/synth.h lib/frond/droplet.h \
	lib/frond/leaf.h lib/frond/nodes.h lib/frond/rbffd.h lib/frond/pde.h
# written by configure from lib/frond/version.h.in
nodist_frondinclude_HEADERS = lib/frond/version.h
if HAVE_PETSC
# installed only with PETSc: it includes <mpi.h>
frondinclude_HEADERS += lib/frond/mpi.h
endif

lib_libfrond_la_SOURCES = \
	lib/core/internal.h lib/core/error.c lib/core/errno_text.c lib/core/alloc.c \
	lib/core/points_impl.h lib/core/points.c lib/core/reader.h lib/core/reader.c \
	lib/core/npy.h lib/core/npy.c \
	lib/core/decimal.h lib/core/decimal.c lib/core/decimal_format.c lib/core/lines.h lib/core/lines.c lib/core/outdir.h lib/core/outdir.c lib/core/testfun.c lib/core/stats.c lib/core/near_sites.c \
	lib/core/scan.c lib/core/ply.h lib/core/ply.c lib/core/surface_write.c \
	lib/kernel/kernel_impl.h lib/kernel/registry.c \
	lib/kernel/mq.c lib/kernel/imq.c lib/kernel/gaussian.c lib/kernel/tps.c \
	lib/kernel/phs.c lib/kernel/wendland.c \
	lib/core/blas.h lib/core/blas_threads.c lib/core/threads.h lib/neighbor/grid.h lib/neighbor/grid.c lib/neighbor/kdtree.h lib/neighbor/kdtree.c lib/neighbor/knn_list.h \
	lib/solver/solver_impl.h lib/solver/dense.h lib/solver/dense.c lib/solver/factor.c \
	lib/solver/options.c lib/solver/registry.c lib/solver/rcond.c lib/solver/csc.c lib/solver/nd.c \
	lib/solver/lu.c lib/solver/ldlt.c lib/solver/saddle.c lib/solver/saddle_rfp.c lib/solver/saddle.h lib/solver/cholesky.c lib/solver/tsvd.c lib/solver/auto.c \
	$(SPARSE_SOURCES) \
	lib/basis/basis.h lib/basis/poly.c lib/basis/assemble.c lib/basis/sparse.c lib/basis/small_lu.c \
	lib/shape/shape_impl.h lib/shape/registry.c lib/shape/settings.c lib/shape/franke.c \
	lib/shape/hardy.c lib/shape/rippa.c lib/shape/density.c lib/shape/auto.c lib/shape/fixed.c \
	lib/rbf/rbf_impl.h lib/rbf/rbf.c lib/rbf/eval.c \
	lib/mesh/mesh_impl.h lib/mesh/mesh.c lib/mesh/predicates.h lib/mesh/predicates.c \
	lib/mesh/hilbert.h lib/mesh/delaunay.c lib/mesh/qhull.c lib/mesh/locate.c \
	lib/mesh/qmesh.c lib/mesh/qmesh_impl.h lib/mesh/qmesh_wire.h lib/mesh/qmesh_spawn.c \
	lib/mesh/triangles_read.c \
	lib/ct/ct_impl.h lib/ct/element.c lib/ct/surface.c lib/ct/gradient_impl.h \
	lib/ct/gradient.c lib/ct/rbf_gradients.c lib/ct/nielson.c lib/ct/lsq.c \
	lib/scheme/scheme_impl.h lib/scheme/registry.c lib/scheme/interp.c lib/scheme/tri.h \
	lib/scheme/tri.c lib/scheme/ct.c lib/scheme/linear.c lib/scheme/rbf.c \
	lib/scheme/pu_tree.h lib/scheme/pu_tree.c lib/scheme/pu.c \
	lib/leaf/picture.c lib/leaf/synth.c lib/leaf/synth_impl.h lib/leaf/droplet.c $(LEAF_SOURCES) \
	$(PDE_SOURCES)
lib_libfrond_la_CPPFLAGS = $(AM_CPPFLAGS) $(QMESH_CPPFLAGS)
lib_libfrond_la_CFLAGS = $(AM_CFLAGS) $(QHULL_CFLAGS) $(CAIRO_CFLAGS) $(PETSC_CFLAGS)
# FROND_DEP_LIBS (configure: Qhull, cairo, CHOLMOD, UMFPACK, PETSc when linked in,
# LAPACK/BLAS) is frond.pc's Libs.private too: change the two together
lib_libfrond_la_LIBADD = $(FROND_DEP_LIBS) $(LIBS)
# libfrond's interface version, libtool's -version-info CURRENT:REVISION:AGE
# (doc/versioning.md).  It is not the package version in AC_INIT: it counts
# changes to the library's binary interface.  Before each release:
#   1. the library's source changed at all since the last release: REVISION + 1;
#   2. an interface (function, type, struct layout, enum value, macro's meaning)
#      was added, removed or changed: CURRENT + 1 and REVISION = 0;
#   3. interfaces were only added: AGE + 1 (programs built against older
#      releases still run);
#   4. an interface was removed or changed incompatibly: AGE = 0 (the soname
#      libfrond.so.N, N = CURRENT - AGE, changes).
# Never decrease one, never derive one from the package version.
FROND_LT_CURRENT = 0
FROND_LT_REVISION = 0
FROND_LT_AGE = 0
lib_libfrond_la_LDFLAGS = $(AM_LDFLAGS) \
	-version-info $(FROND_LT_CURRENT):$(FROND_LT_REVISION):$(FROND_LT_AGE) $(OPENMP_CFLAGS)
# N of libfrond.so.N, for the shell of a recipe
FROND_SOVERSION = $$(($(FROND_LT_CURRENT) - $(FROND_LT_AGE)))

# Gmsh runs in this helper, a child process per mesh (lib/mesh/qmesh_spawn.c):
# libfrond looks for it at $FROND_QMESH, then where it is installed, then in
# the build tree (so that uninstalled programs mesh too)
QMESH_CPPFLAGS =
QMESH_TESTS_ENVIRONMENT =
if HAVE_GMSH
pkglibexec_PROGRAMS = lib/frond-qmesh
lib_frond_qmesh_SOURCES = lib/mesh/qmesh_helper.c lib/mesh/qmesh_wire.h
lib_frond_qmesh_CFLAGS = $(FROND_CFLAGS)
lib_frond_qmesh_LDADD = $(GMSH_LIBS) -lm
QMESH_CPPFLAGS += -DFROND_QMESH_INSTALLED='"$(pkglibexecdir)/frond-qmesh"' \
	-DFROND_QMESH_BUILT='"$(abs_top_builddir)/lib/frond-qmesh"'
QMESH_TESTS_ENVIRONMENT += FROND_QMESH='$(abs_top_builddir)/lib/frond-qmesh'; export FROND_QMESH;
endif

pkgconfigdir = $(libdir)/pkgconfig
pkgconfig_DATA = frond.pc

# ---- the command line ----------------------------------------------------------
bin_PROGRAMS = cli/frond
cli_frond_SOURCES = cli/main.c cli/cli.h cli/common.c cli/cmd_interp.c cli/cmd_shape.c cli/cmd_demo.c \
	cli/cmd_compare.c cli/cmd_synth_leaf.c cli/cmd_droplet.c cli/cmd_leaf.c cli/cmd_pde.c
cli_frond_LDADD = lib/libfrond.la
cli_frond_LDFLAGS = $(AM_LDFLAGS) $(OPENMP_CFLAGS)

# ---- tests --------------------------------------------------------------------------
AM_TESTS_ENVIRONMENT = \
	FROND='$(abs_top_builddir)/cli/frond'; export FROND; \
	FROND_SRCDIR='$(abs_top_srcdir)'; export FROND_SRCDIR; \
	FROND_DATA="$${FROND_DATA:-$(abs_top_srcdir)/../shared/data}"; export FROND_DATA; \
	OPENBLAS_NUM_THREADS="$${OPENBLAS_NUM_THREADS:-1}"; export OPENBLAS_NUM_THREADS; \
	MPIEXEC='$(MPIEXEC)'; export MPIEXEC; \
	FROND_PACKAGE_VERSION='$(PACKAGE_VERSION)'; export FROND_PACKAGE_VERSION; \
	FROND_MAKE='$(MAKE)'; export FROND_MAKE; \
	FROND_CC='$(CC)'; export FROND_CC; \
	FROND_PKG_CONFIG='$(PKG_CONFIG)'; export FROND_PKG_CONFIG; \
	FROND_SOVERSION=$(FROND_SOVERSION); export FROND_SOVERSION; \
	$(QMESH_TESTS_ENVIRONMENT)

CLI_TESTS = tests/cli/test_interp.sh tests/cli/test_shape.sh tests/cli/test_bad_input.sh \
	tests/cli/test_schemes.sh tests/cli/test_compare.sh \
	tests/cli/test_leaf.sh tests/cli/test_sparse.sh tests/cli/test_pde.sh tests/cli/test_npy.sh \
	tests/cli/test_version.sh
# the man page against every subcommand's --help and option table, and its rendering
CLI_TESTS += tests/cli/test_manpage.sh
# the README's library example is built and run with the tests
check_PROGRAMS = examples/rbf_basic examples/droplet examples/leaf examples/pde/poisson \
	examples/pde/leaf_poisson
examples_pde_poisson_SOURCES = examples/pde/poisson.c
examples_pde_poisson_LDADD = lib/libfrond.la -lm
examples_pde_leaf_poisson_SOURCES = examples/pde/leaf_poisson.c
examples_pde_leaf_poisson_LDADD = lib/libfrond.la -lm
examples_leaf_SOURCES = examples/leaf.c
examples_leaf_LDADD = lib/libfrond.la -lm
examples_droplet_SOURCES = examples/droplet.c
examples_droplet_LDADD = lib/libfrond.la -lm
examples_rbf_basic_SOURCES = examples/rbf_basic.c
examples_rbf_basic_LDADD = lib/libfrond.la -lm
# frond.pc and libfrond.a: make install into a scratch DESTDIR, then the
# example linked statically through pkg-config
PKG_TESTS = tests/pkg/test_static.sh
TESTS = $(CLI_TESTS) $(PKG_TESTS) examples/rbf_basic examples/droplet examples/leaf examples/pde/poisson \
	examples/pde/leaf_poisson
if HAVE_CHECK
UNIT_TESTS = tests/test_points tests/test_kernel tests/test_solver tests/test_shape \
	tests/test_rbf tests/test_toms792 tests/test_mesh tests/test_ct tests/test_gradient \
	tests/test_interp tests/test_scan tests/test_picture tests/test_qmesh tests/test_synth \
	tests/test_droplet tests/test_leaf tests/test_sparse tests/test_nodes tests/test_rbffd \
	tests/test_pde tests/test_linear_precision tests/test_pu tests/test_npy tests/test_reader \
	tests/test_version tests/test_kdtree tests/test_leaf_clean tests/test_flatten \
	tests/test_leaf_curl
check_PROGRAMS += $(UNIT_TESTS)
TESTS += $(UNIT_TESTS)
TEST_COMMON_CFLAGS = $(AM_CFLAGS) $(CHECK_CFLAGS)
TEST_COMMON_LDADD = lib/libfrond.la $(CHECK_LIBS) $(LAPACK_LIBS) $(OPENMP_CFLAGS) -lm
tests_test_points_SOURCES = tests/test_points.c tests/testutil.h tests/testutil.c
tests_test_points_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_points_LDADD = $(TEST_COMMON_LDADD)
tests_test_kernel_SOURCES = tests/test_kernel.c tests/testutil.h tests/testutil.c
tests_test_kernel_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_kernel_LDADD = $(TEST_COMMON_LDADD)
tests_test_solver_SOURCES = tests/test_solver.c tests/testutil.h tests/testutil.c
tests_test_solver_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_solver_LDADD = $(TEST_COMMON_LDADD)
tests_test_shape_SOURCES = tests/test_shape.c tests/testutil.h tests/testutil.c
tests_test_shape_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_shape_LDADD = $(TEST_COMMON_LDADD)
tests_test_rbf_SOURCES = tests/test_rbf.c tests/testutil.h tests/testutil.c
tests_test_rbf_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_rbf_LDADD = $(TEST_COMMON_LDADD)
tests_test_toms792_SOURCES = tests/test_toms792.c tests/testutil.h tests/testutil.c
tests_test_toms792_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_toms792_LDADD = $(TEST_COMMON_LDADD)
tests_test_mesh_SOURCES = tests/test_mesh.c tests/testutil.h tests/testutil.c
tests_test_mesh_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_mesh_LDADD = $(TEST_COMMON_LDADD)
tests_test_ct_SOURCES = tests/test_ct.c tests/testutil.h tests/testutil.c
tests_test_ct_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_ct_LDADD = $(TEST_COMMON_LDADD)
tests_test_gradient_SOURCES = tests/test_gradient.c tests/testutil.h tests/testutil.c
tests_test_gradient_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_gradient_LDADD = $(TEST_COMMON_LDADD)
tests_test_interp_SOURCES = tests/test_interp.c tests/testutil.h tests/testutil.c
tests_test_interp_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_interp_LDADD = $(TEST_COMMON_LDADD)
tests_test_scan_SOURCES = tests/test_scan.c tests/testutil.h tests/testutil.c
tests_test_scan_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_scan_LDADD = $(TEST_COMMON_LDADD)
tests_test_picture_SOURCES = tests/test_picture.c tests/testutil.h tests/testutil.c
tests_test_picture_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_picture_LDADD = $(TEST_COMMON_LDADD) $(CAIRO_LIBS)
tests_test_qmesh_SOURCES = tests/test_qmesh.c tests/testutil.h tests/testutil.c
tests_test_qmesh_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_qmesh_LDADD = $(TEST_COMMON_LDADD)
tests_test_synth_SOURCES = tests/test_synth.c tests/testutil.h tests/testutil.c
tests_test_synth_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_synth_LDADD = $(TEST_COMMON_LDADD)
tests_test_droplet_SOURCES = tests/test_droplet.c tests/testutil.h tests/testutil.c
tests_test_droplet_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_droplet_LDADD = $(TEST_COMMON_LDADD)
tests_test_kdtree_SOURCES = tests/test_kdtree.c tests/testutil.h tests/testutil.c
tests_test_kdtree_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_kdtree_LDADD = $(TEST_COMMON_LDADD)
tests_test_leaf_clean_SOURCES = tests/test_leaf_clean.c tests/testutil.h tests/testutil.c
tests_test_leaf_clean_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_leaf_clean_LDADD = $(TEST_COMMON_LDADD)
tests_test_leaf_curl_SOURCES = tests/test_leaf_curl.c tests/testutil.h tests/testutil.c
tests_test_leaf_curl_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_leaf_curl_LDADD = $(TEST_COMMON_LDADD)
tests_test_flatten_SOURCES = tests/test_flatten.c tests/testutil.h tests/testutil.c
tests_test_flatten_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_flatten_LDADD = $(TEST_COMMON_LDADD)
tests_test_sparse_SOURCES = tests/test_sparse.c tests/testutil.h tests/testutil.c
tests_test_sparse_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_sparse_LDADD = $(TEST_COMMON_LDADD)
tests_test_leaf_SOURCES = tests/test_leaf.c tests/testutil.h tests/testutil.c
tests_test_leaf_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_leaf_LDADD = $(TEST_COMMON_LDADD)
tests_test_rbffd_SOURCES = tests/test_rbffd.c tests/testutil.h tests/testutil.c
tests_test_rbffd_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_rbffd_LDADD = $(TEST_COMMON_LDADD)
tests_test_nodes_SOURCES = tests/test_nodes.c tests/testutil.h tests/testutil.c
tests_test_nodes_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_nodes_LDADD = $(TEST_COMMON_LDADD)
tests_test_pde_SOURCES = tests/test_pde.c tests/testutil.h tests/testutil.c
tests_test_pde_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_pde_LDADD = $(TEST_COMMON_LDADD)
tests_test_linear_precision_SOURCES = tests/test_linear_precision.c tests/testutil.h tests/testutil.c
tests_test_linear_precision_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_linear_precision_LDADD = $(TEST_COMMON_LDADD)
tests_test_pu_SOURCES = tests/test_pu.c tests/testutil.h tests/testutil.c
tests_test_pu_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_pu_LDADD = $(TEST_COMMON_LDADD)
tests_test_npy_SOURCES = tests/test_npy.c tests/testutil.h tests/testutil.c
tests_test_npy_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_npy_LDADD = $(TEST_COMMON_LDADD)
tests_test_reader_SOURCES = tests/test_reader.c tests/testutil.h tests/testutil.c
tests_test_reader_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_reader_LDADD = $(TEST_COMMON_LDADD)
tests_test_version_SOURCES = tests/test_version.c tests/testutil.h tests/testutil.c
tests_test_version_CFLAGS = $(TEST_COMMON_CFLAGS)
tests_test_version_LDADD = $(TEST_COMMON_LDADD)
else
check-local:
	@echo "Check (libcheck) was not found: unit tests not built; ./quickstart installs it" >&2; exit 1
endif

# the PETSc back end under MPI: tests/mpi/run.sh runs the suite serially and on two ranks,
# tests/mpi/cli.sh the CLI, examples/mpi_rbf.sh the MPI example on two ranks
if HAVE_PETSC
if HAVE_CHECK
check_PROGRAMS += tests/test_petsc
tests_test_petsc_SOURCES = tests/test_petsc.c tests/testutil.h tests/testutil.c
tests_test_petsc_CFLAGS = $(TEST_COMMON_CFLAGS) $(PETSC_CFLAGS)
tests_test_petsc_LDADD = $(TEST_COMMON_LDADD) $(PETSC_LIBS)
TESTS += tests/mpi/run.sh
endif
TESTS += tests/mpi/cli.sh
TESTS += tests/mpi/pde.sh
check_PROGRAMS += examples/mpi_rbf
examples_mpi_rbf_SOURCES = examples/mpi_rbf.c
examples_mpi_rbf_CFLAGS = $(AM_CFLAGS) $(PETSC_CFLAGS)
examples_mpi_rbf_LDADD = lib/libfrond.la $(PETSC_LIBS) -lm
TESTS += examples/mpi_rbf.sh
endif

# ---- benchmarks (not tests) ----------------------------------------------------------
EXTRA_PROGRAMS = bench/bench_dense bench/bench_delaunay bench/bench_ct bench/bench_nodes \
	bench/bench_fd_poisson bench/bench_read
bench_bench_dense_SOURCES = bench/bench_dense.c
bench_bench_dense_LDADD = lib/libfrond.la $(LAPACK_LIBS) -lm
bench_bench_delaunay_SOURCES = bench/bench_delaunay.c
bench_bench_delaunay_LDADD = lib/libfrond.la -lm
bench_bench_ct_SOURCES = bench/bench_ct.c
bench_bench_ct_LDADD = lib/libfrond.la -lm
bench_bench_nodes_SOURCES = bench/bench_nodes.c
bench_bench_nodes_LDADD = lib/libfrond.la -lm
bench_bench_fd_poisson_SOURCES = bench/bench_fd_poisson.c
bench_bench_fd_poisson_LDADD = lib/libfrond.la -lm
bench_bench_read_SOURCES = bench/bench_read.c
bench_bench_read_LDADD = lib/libfrond.la -lm
CLEANFILES = $(EXTRA_PROGRAMS)

# the licence travels with binaries too
dist_doc_DATA = README.md COPYING AUTHORS

EXTRA_DIST = README.md COPYING AUTHORS quickstart .ci/run frond.pc.in $(CLI_TESTS) tests/cli/common.sh \
	$(PKG_TESTS) \
	bench/run_bench.sh bench/rbf_vs_scipy.py bench/ct_vs_scipy.py bench/toms792.py bench/leaves.py \
	doc/manual.md doc/accuracy.md doc/benchmarks.md doc/leaves.md doc/versioning.md \
	doc/leaves/soybean-20190508T043118-pot1_1.png \
	doc/leaves/soybean-20190508T043118-pot1_15.png \
	doc/leaves/soybean-20190508T043118-pot1_17.png \
	doc/leaves/soybean-20190508T043118-pot1_36.png \
	doc/leaves/sugarbeet-20170829T010129-pot1_1.png \
	doc/leaves/sugarbeet-20170830T140748-pot2_3.png \
	doc/leaves/sugarbeet-20170904T033001-pot2_1.png \
	doc/leaves/sugarbeet-20170904T115033-pot1_7.png \
	bench/sparse_vs_scipy.py bench/solvers.py bench/benchlib.py bench/pde.py bench/pu_vs_scipy.py \
	doc/pde.md doc/pde_convergence.png doc/pde_disk.png doc/pu_scaling.png doc/solvers.png
EXTRA_DIST += tests/mpi/run.sh tests/mpi/common.sh tests/mpi/cli.sh tests/mpi/pde.sh examples/mpi_rbf.sh

# ---- the Python package frond (python/frond, ctypes over libfrond) --------------------
# Installed into $(pkgpythondir) ($(pythondir)/frond) with _config.py, which tells it
# the installed libdir.  The build tree holds a copy of the package in python/frond
# with _buildpath.py naming the build tree's libfrond, so that
#   PYTHONPATH=$(abs_top_builddir)/python python3 -c 'import frond'
# uses the library just built (_buildpath.py is never installed).
FROND_PY_SOURCES = python/frond/__init__.py python/frond/_lib.py python/frond/_errors.py \
	python/frond/_arrays.py python/frond/_interp.py python/frond/_tools.py \
	python/frond/_leaf.py
if HAVE_PYTHON
pkgpython_PYTHON = $(FROND_PY_SOURCES)
nodist_pkgpython_PYTHON = python/frond/_config.py
all-local: python-build-tree
endif
EXTRA_DIST += $(FROND_PY_SOURCES)

# rewritten (when it changes) by every make, so that `make install prefix=DIR` records DIR
python/frond/_config.py: python-force
	@$(MKDIR_P) python/frond && \
	{ echo '# Written by make: where the installed package finds libfrond.'; \
	  echo 'LIBDIR = "$(libdir)"'; \
	  echo "SOVERSION = \"$(FROND_SOVERSION)\""; } > $@-t && \
	if cmp -s $@-t $@; then rm -f $@-t; else echo "  GEN      $@"; mv $@-t $@; fi
python-force:

# the package in the build tree: the sources (copied unless building in the
# source tree) and _buildpath.py
python-build-tree: python/frond/_config.py
	@$(MKDIR_P) python/frond
	@for f in $(FROND_PY_SOURCES); do \
	  if test ! "$(srcdir)/$$f" -ef "$$f" && ! cmp -s "$(srcdir)/$$f" "$$f"; then \
	    echo "  CP       $$f"; cp "$(srcdir)/$$f" "$$f" || exit 1; \
	  fi; \
	done
	@echo "LIBRARY = \"$(abs_top_builddir)/lib/.libs/libfrond.so.$(FROND_SOVERSION)\"" \
	  > python/frond/_buildpath.py-t; \
	if cmp -s python/frond/_buildpath.py-t python/frond/_buildpath.py; then \
	  rm -f python/frond/_buildpath.py-t; \
	else echo "  GEN      python/frond/_buildpath.py"; \
	  mv python/frond/_buildpath.py-t python/frond/_buildpath.py; fi
.PHONY: python-build-tree python-clean python-force

python-clean:
	rm -f python/frond/_config.py python/frond/_buildpath.py
	rm -rf python/frond/__pycache__
	@if test ! "$(srcdir)/python/frond/__init__.py" -ef python/frond/__init__.py; then \
	  for f in $(FROND_PY_SOURCES); do rm -f "$$f"; done; \
	fi

# the package's tests: the core suite and, where scipy is, the agreement with
# scipy.interpolate (each exits 77, a visible SKIP, without Python 3 or NumPy / scipy)
PYTHON_TESTS = tests/python/core.sh tests/python/scipy.sh
TESTS += $(PYTHON_TESTS)
AM_TESTS_ENVIRONMENT += \
	FROND_PYTHON='$(PYTHON)'; export FROND_PYTHON; \
	FROND_BUILDDIR='$(abs_top_builddir)'; export FROND_BUILDDIR;
EXTRA_DIST += $(PYTHON_TESTS) tests/python/common.sh tests/python/util.py \
	tests/python/test_frond.py tests/python/test_scipy.py bench/python_vs_scipy.py doc/python.md

# doc/tutorial.md's three walk-throughs, run as written against the build tree and checked
# where the text states a result (tests/doc/tutorial.sh; each skips visibly what cannot run)
DOC_TESTS = tests/doc/test_tutorial_compare.sh tests/doc/test_tutorial_leaf.sh \
	tests/doc/test_tutorial_c.sh
TESTS += $(DOC_TESTS)
EXTRA_DIST += $(DOC_TESTS) tests/doc/tutorial.sh doc/tutorial.md

dist_man_MANS = doc/frond.1

# ---- fuzzing (not part of make check): see tests/fuzz/README.md -------------------------
# `make fuzz` builds the targets with clang under ASan + UBSan + libFuzzer in _build-fuzz and
# runs each: FUZZ_RUNS=N executions per target (default 2000), or FUZZ_SECONDS=S each;
# FUZZ_TARGETS="points scan ply boundary triangles options interp" picks some.
FUZZ_FILES = tests/fuzz/README.md tests/fuzz/run.sh tests/fuzz/fuzz_util.h \
	tests/fuzz/fuzz_points.c tests/fuzz/fuzz_scan.c tests/fuzz/fuzz_ply.c \
	tests/fuzz/fuzz_boundary.c tests/fuzz/fuzz_triangles.c tests/fuzz/fuzz_options.c \
	tests/fuzz/fuzz_interp.c tests/fuzz/fuzz_npy.c tests/fuzz/ply.dict tests/fuzz/options.dict tests/fuzz/corpus
EXTRA_DIST += $(FUZZ_FILES)
fuzz:
	FUZZ_RUNS='$(FUZZ_RUNS)' FUZZ_SECONDS='$(FUZZ_SECONDS)' FUZZ_TARGETS='$(FUZZ_TARGETS)' \
	  $(SHELL) '$(top_srcdir)/tests/fuzz/run.sh' '$(top_srcdir)' '$(abs_top_builddir)'
.PHONY: fuzz

# In a git checkout, every file git tracks must be in the tarball: a file left
# out of EXTRA_DIST stops `make dist` here rather than reaching a user.
dist-hook:
	@if (cd '$(srcdir)' && git rev-parse --is-inside-work-tree) >/dev/null 2>&1; then \
	  missing=`(cd '$(srcdir)' && git ls-files) | grep -v -x -e .gitignore -e m4/.keep | \
	    while read -r f; do test -e '$(distdir)'/"$$f" || echo "$$f"; done`; \
	  if test -n "$$missing"; then \
	    echo "git tracks files that are not in the tarball (EXTRA_DIST, Makefile.am):" $$missing >&2; \
	    exit 1; \
	  fi; \
	fi

clean-local: python-clean doc-clean
	rm -rf examples/leaf-output examples/pde-leaf-output _build-fuzz

# ---- the API reference: make doc ---------------------------------------------------------
# doxygen over the public headers (lib/frond.h, lib/frond/*.h) with doc/Doxyfile, which
# configure writes from doc/Doxyfile.in, into the build tree's doc/api (HTML).  Every
# entity and parameter must be documented: any warning fails the target.
doc: doc/Doxyfile
	@if test -z '$(DOXYGEN)'; then \
	  echo "make doc: doxygen was not found by configure; install it (Debian: apt-get install doxygen) and run configure again" >&2; \
	  exit 1; \
	fi
	rm -rf doc/api
	$(DOXYGEN) doc/Doxyfile
	@echo "make doc: the API reference is in $(abs_top_builddir)/doc/api/index.html"
doc-clean:
	rm -rf doc/api
.PHONY: doc doc-clean
