dnl SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
AC_PREREQ([2.69])
AC_INIT([frond], [0.1.0], [], [frond])
AC_CONFIG_SRCDIR([lib/frond.h])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_MACRO_DIR([m4])
AC_CONFIG_HEADERS([config.h])
dnl The package version, MAJOR.MINOR.PATCH, also as numbers for <frond/version.h>.
dnl libfrond's libtool -version-info is a separate number (Makefile.am, doc/versioning.md).
AS_CASE([$PACKAGE_VERSION], [[[0-9]*.[0-9]*.[0-9]*]], [],
  [AC_MSG_ERROR([the package version $PACKAGE_VERSION is not MAJOR.MINOR.PATCH])])
FROND_VERSION_MAJOR=`echo "$PACKAGE_VERSION" | sed 's/^\([[0-9]]*\)\..*/\1/'`
FROND_VERSION_MINOR=`echo "$PACKAGE_VERSION" | sed 's/^[[0-9]]*\.\([[0-9]]*\)\..*/\1/'`
FROND_VERSION_PATCH=`echo "$PACKAGE_VERSION" | sed 's/^[[0-9]]*\.[[0-9]]*\.\([[0-9]]*\).*/\1/'`
AC_SUBST([FROND_VERSION_MAJOR])
AC_SUBST([FROND_VERSION_MINOR])
AC_SUBST([FROND_VERSION_PATCH])
dnl The numerical loops want -O3 (loop versioning lets them vectorise);
dnl a CFLAGS given by the user is kept as it is.
AS_IF([test -z "${CFLAGS+set}"], [CFLAGS="-g -O3"])
AM_INIT_AUTOMAKE([1.16 foreign subdir-objects -Wall -Werror parallel-tests color-tests])
AM_SILENT_RULES([yes])
AM_PROG_AR
LT_INIT

AC_PROG_CC
AS_IF([test "x$ac_cv_prog_cc_c11" = xno], [AC_MSG_ERROR([a C11 compiler is required])])
AC_C_INLINE
AC_SEARCH_LIBS([sqrt], [m], [], [AC_MSG_ERROR([libm not found])])

dnl ---- warnings and sanitizers ------------------------------------------
FROND_CFLAGS="-Wall -Wextra -Wno-unused-parameter -Wshadow -Wstrict-prototypes -fno-math-errno"
AC_ARG_ENABLE([sanitizers],
  [AS_HELP_STRING([--enable-sanitizers], [build with AddressSanitizer and UBSan])],
  [], [enable_sanitizers=no])
AS_IF([test "x$enable_sanitizers" = xyes], [
  FROND_CFLAGS="$FROND_CFLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
  FROND_LDFLAGS="-fsanitize=address,undefined"
])
AC_SUBST([FROND_CFLAGS])
AC_SUBST([FROND_LDFLAGS])

dnl ---- OpenMP (optional: evaluation loops) --------------------------------
AC_OPENMP
AC_SUBST([OPENMP_CFLAGS])

dnl ---- BLAS/LAPACK: LAPACK_LIBS, --with-lapack, OpenBLAS, reference ------
AC_ARG_VAR([LAPACK_LIBS], [linker flags for LAPACK and BLAS (overrides detection)])
AC_ARG_WITH([lapack],
  [AS_HELP_STRING([--with-lapack=LIBS], [use LIBS for LAPACK and BLAS])],
  [AS_IF([test "x$withval" != xyes && test "x$withval" != xno], [LAPACK_LIBS="$withval"])])
frond_lapack=""
AS_IF([test -n "$LAPACK_LIBS"], [
  save_LIBS=$LIBS; LIBS="$LAPACK_LIBS $LIBS"
  AC_CHECK_FUNC([dgetrf_], [frond_lapack="$LAPACK_LIBS"],
    [AC_MSG_ERROR([LAPACK_LIBS="$LAPACK_LIBS" does not provide dgetrf_])])
  LIBS=$save_LIBS
], [
  for cand in "-lopenblas" "-llapack -lopenblas" "-llapack -lblas"; do
    AC_MSG_CHECKING([for dgetrf_ and dgemm_ in $cand])
    save_LIBS=$LIBS; LIBS="$cand $LIBS"
    AC_LINK_IFELSE([AC_LANG_CALL([], [dgetrf_])
                    ], [frond_ok=yes], [frond_ok=no])
    AS_IF([test $frond_ok = yes], [AC_LINK_IFELSE([AC_LANG_CALL([], [dgemm_])], [], [frond_ok=no])])
    AS_IF([test $frond_ok = yes], [AC_LINK_IFELSE([AC_LANG_CALL([], [dsyevr_])], [], [frond_ok=no])])
    LIBS=$save_LIBS
    AC_MSG_RESULT([$frond_ok])
    AS_IF([test $frond_ok = yes], [frond_lapack="$cand"; break])
  done
  AS_IF([test -z "$frond_lapack"],
    [AC_MSG_ERROR([no LAPACK/BLAS found: install libopenblas-dev or set LAPACK_LIBS])])
  LAPACK_LIBS="$frond_lapack"
])
AC_SUBST([LAPACK_LIBS])

dnl ---- Check (unit tests) ---------------------------------------------------
PKG_CHECK_MODULES([CHECK], [check >= 0.9.10], [have_check=yes], [have_check=no])
AM_CONDITIONAL([HAVE_CHECK], [test "x$have_check" = xyes])

dnl ---- Qhull (reentrant) ---------------------------------------------------
PKG_CHECK_MODULES([QHULL], [qhull_r], [have_qhull=yes], [have_qhull=no])
AS_IF([test "x$have_qhull" = xyes], [AC_DEFINE([FROND_HAVE_QHULL], [1], [qhull_r available])])
AM_CONDITIONAL([HAVE_QHULL], [test "x$have_qhull" = xyes])

dnl ---- SuiteSparse: Debian 12 ships no .pc files ---------------------------
dnl frond_index is 64-bit: the 64-bit entry points (cholmod_l_*, umfpack_dl_*) are what
dnl the back ends call, so those are what is checked.
dnl UMFPACK and CHOLMOD's Supernodal module are GPL-2.0-or-later: a libfrond that
dnl links either is covered by the GPL as a whole, so each can be left out
dnl (--without-umfpack, --without-cholmod) to keep the build BSD-3-Clause.
AC_ARG_WITH([cholmod],
  [AS_HELP_STRING([--with-cholmod=auto|yes|no],
    [build the CHOLMOD sparse Cholesky back end (GPL: SuiteSparse's Supernodal module; default auto)])],
  [], [with_cholmod=auto])
AC_ARG_WITH([umfpack],
  [AS_HELP_STRING([--with-umfpack=auto|yes|no],
    [build the UMFPACK sparse LU back end (GPL; default auto)])],
  [], [with_umfpack=auto])
have_cholmod=no; have_umfpack=no
AS_IF([test "x$with_cholmod" != xno], [
  AC_CHECK_HEADER([suitesparse/cholmod.h], [
    AC_CHECK_LIB([cholmod], [cholmod_l_start], [have_cholmod=yes; CHOLMOD_LIBS="-lcholmod -lsuitesparseconfig"], [], [$LAPACK_LIBS])])
  AS_IF([test $have_cholmod = no && test "x$with_cholmod" = xyes],
    [AC_MSG_ERROR([--with-cholmod=yes but CHOLMOD was not found (Debian: libsuitesparse-dev)])])
])
AS_IF([test "x$with_umfpack" != xno], [
  AC_CHECK_HEADER([suitesparse/umfpack.h], [
    AC_CHECK_LIB([umfpack], [umfpack_dl_symbolic], [have_umfpack=yes; UMFPACK_LIBS="-lumfpack -lsuitesparseconfig"], [], [$LAPACK_LIBS])])
  AS_IF([test $have_umfpack = no && test "x$with_umfpack" = xyes],
    [AC_MSG_ERROR([--with-umfpack=yes but UMFPACK was not found (Debian: libsuitesparse-dev)])])
])
frond_cholmod_summary=$have_cholmod; frond_umfpack_summary=$have_umfpack
frond_gpl_parts=
AS_IF([test $have_cholmod = yes], [AC_DEFINE([FROND_HAVE_CHOLMOD], [1], [CHOLMOD available])
  frond_cholmod_summary="yes (GPL: SuiteSparse's Supernodal module; --without-cholmod leaves it out)"
  frond_gpl_parts="CHOLMOD"])
AS_IF([test $have_umfpack = yes], [AC_DEFINE([FROND_HAVE_UMFPACK], [1], [UMFPACK available])
  frond_umfpack_summary="yes (GPL; --without-umfpack leaves it out)"
  frond_gpl_parts="${frond_gpl_parts:+$frond_gpl_parts and }UMFPACK"])
AS_IF([test $have_cholmod = no && test "x$with_cholmod" = xno], [frond_cholmod_summary="no (--without-cholmod)"])
AS_IF([test $have_umfpack = no && test "x$with_umfpack" = xno], [frond_umfpack_summary="no (--without-umfpack)"])
AS_IF([test -n "$frond_gpl_parts"],
  [frond_licence="GPL-2.0-or-later as a whole (frond's code is BSD-3-Clause; libfrond links $frond_gpl_parts, GPL-2.0-or-later: see README, Licence)"],
  [frond_licence="BSD-3-Clause (no GPL part linked into libfrond)"])
AC_SUBST([CHOLMOD_LIBS])
AC_SUBST([UMFPACK_LIBS])
AM_CONDITIONAL([HAVE_CHOLMOD], [test $have_cholmod = yes])
AM_CONDITIONAL([HAVE_UMFPACK], [test $have_umfpack = yes])

dnl ---- PETSc: --with-petsc=auto|yes|no ---------------------------------------
dnl The back end is a module (frond-petsc.so) that libfrond loads on first use:
dnl linking PETSc and MPI into libfrond itself would cost every frond process
dnl about a hundred libraries at start-up.  Static-only builds link it in.
AC_ARG_WITH([petsc],
  [AS_HELP_STRING([--with-petsc=auto|yes|no], [build the PETSc back end (default auto)])],
  [], [with_petsc=auto])
have_petsc=no
AS_IF([test "x$with_petsc" != xno], [
  PKG_CHECK_MODULES([PETSC], [PETSc mpi-c], [have_petsc=yes],
    [AS_IF([test "x$with_petsc" = xyes], [AC_MSG_ERROR([--with-petsc=yes but PETSc or MPI not found by pkg-config])])])
])
AS_IF([test $have_petsc = yes], [
  AC_DEFINE([FROND_HAVE_PETSC], [1], [PETSc available])
  AC_PATH_PROGS([MPIEXEC], [mpiexec mpirun], [no])
  AS_IF([test "x$enable_shared" != xyes],
    [AC_DEFINE([FROND_PETSC_LINKED], [1], [the PETSc back end is linked into libfrond])],
    [AC_SEARCH_LIBS([dlopen], [dl])])
])
AC_SUBST([MPIEXEC])
AM_CONDITIONAL([HAVE_PETSC], [test $have_petsc = yes])
AM_CONDITIONAL([PETSC_MODULE], [test $have_petsc = yes && test "x$enable_shared" = xyes])

dnl ---- Gmsh (C API): --with-gmsh=auto|yes|no ---------------------------------
dnl Linked only into the helper program frond-qmesh (lib/mesh/qmesh_helper.c),
dnl which libfrond runs in a child process for each mesh: Gmsh's process-wide
dnl state stays out of the caller's process, and programs that do not mesh do
dnl not load Gmsh's ~90 libraries.  Gmsh is GPL-2.0-or-later, so the helper is
dnl too; libfrond itself does not link it.
AC_ARG_WITH([gmsh],
  [AS_HELP_STRING([--with-gmsh=auto|yes|no],
    [build the Gmsh meshing helper frond-qmesh (GPL; default auto)])],
  [], [with_gmsh=auto])
have_gmsh=no
GMSH_LIBS=
AS_IF([test "x$with_gmsh" != xno], [
  AC_CHECK_HEADER([gmshc.h], [AC_CHECK_LIB([gmsh], [gmshInitialize], [have_gmsh=yes])])
  AS_IF([test $have_gmsh = no && test "x$with_gmsh" = xyes],
    [AC_MSG_ERROR([--with-gmsh=yes but Gmsh's C API was not found (Debian: libgmsh-dev)])])
])
frond_gmsh_summary=$have_gmsh
AS_IF([test $have_gmsh = yes], [
  AC_DEFINE([FROND_HAVE_GMSH], [1], [Gmsh C API available (the helper frond-qmesh is built)])
  GMSH_LIBS=-lgmsh
  frond_gmsh_summary="yes (only in the helper frond-qmesh, which is then GPL; --without-gmsh leaves it out)"
], [test "x$with_gmsh" = xno], [frond_gmsh_summary="no (--without-gmsh)"])
AC_SUBST([GMSH_LIBS])
AM_CONDITIONAL([HAVE_GMSH], [test $have_gmsh = yes])

dnl ---- pictures: PLplot or cairo -----------------------------------------------
PKG_CHECK_MODULES([PLPLOT], [plplot], [have_plplot=yes], [have_plplot=no])
PKG_CHECK_MODULES([CAIRO], [cairo], [have_cairo=yes], [have_cairo=no])
AS_IF([test $have_plplot = yes], [AC_DEFINE([FROND_HAVE_PLPLOT], [1], [PLplot available])])
AS_IF([test $have_cairo = yes], [AC_DEFINE([FROND_HAVE_CAIRO], [1], [cairo available])])
AM_CONDITIONAL([HAVE_PLPLOT], [test $have_plplot = yes])
AM_CONDITIONAL([HAVE_CAIRO], [test $have_cairo = yes])

dnl ---- peers for bench/ (never the library) ------------------------------------
AC_PATH_PROGS([PYTHON3], [python3], [no], [/usr/bin$PATH_SEPARATOR$PATH])

dnl ---- the Python package frond (python/frond): ctypes over libfrond, NumPy -------
dnl Pure Python, so nothing is compiled: it needs an interpreter to byte-compile
dnl and a place to install, and a shared libfrond to load.  Without Python 3 it
dnl is skipped with a notice, not an error.  PYTHON=... chooses the interpreter;
dnl otherwise the first of python3 on PATH and /usr/bin/python3 that has NumPy
dnl (a private python3 first on PATH, such as pyenv's, often lacks it, while
dnl Debian's /usr/bin/python3 has python3-numpy).
AC_ARG_ENABLE([python],
  [AS_HELP_STRING([--disable-python], [do not build and install the Python package frond])],
  [], [enable_python=auto])
have_python=no
have_numpy=no
frond_python_why=
AS_IF([test "x$enable_python" = xno], [frond_python_why="disabled (--disable-python)"],
      [test "x$enable_shared" != xyes], [frond_python_why="needs a shared libfrond (ctypes loads it)"],
[
  AS_IF([test -z "$PYTHON"], [
    AC_MSG_CHECKING([for a Python 3 with NumPy])
    frond_py_first=
    for frond_py in `command -v python3 2>/dev/null` /usr/bin/python3; do
      test -x "$frond_py" || continue
      test -n "$frond_py_first" || frond_py_first=$frond_py
      AS_IF(["$frond_py" -c 'import numpy' >/dev/null 2>&1], [PYTHON=$frond_py; break])
    done
    AS_IF([test -z "$PYTHON" && test -n "$frond_py_first"], [PYTHON=$frond_py_first])
    AC_MSG_RESULT([${PYTHON:-none}])
  ])
  AM_PATH_PYTHON([3.6], [], [:])
  AS_IF([test "x$PYTHON" = x:], [frond_python_why="no Python 3 found"], [
    have_python=yes
    dnl Debian's python3 reads PREFIX/lib/python3.X/dist-packages, not the
    dnl site-packages automake picks, for prefixes other than /usr: follow it.
    frond_prefix=$prefix
    test "x$frond_prefix" = xNONE && frond_prefix=$ac_default_prefix
    AS_IF([test "x$pythondir" = 'x${PYTHON_PREFIX}/lib/python'"$PYTHON_VERSION"'/site-packages'], [
      AS_IF(["$PYTHON" -c "import sys; d = '$frond_prefix/lib/python$PYTHON_VERSION/'; sys.exit(not (d + 'dist-packages' in sys.path and d + 'site-packages' not in sys.path))" >/dev/null 2>&1],
        [pythondir='${PYTHON_PREFIX}/lib/python'"$PYTHON_VERSION"'/dist-packages'
         AC_MSG_NOTICE([$PYTHON reads dist-packages: the Python package goes to $pythondir])])
    ])
    frond_pythondir=`prefix=$frond_prefix; PYTHON_PREFIX=$frond_prefix; eval echo "$pythondir"`
    AC_MSG_CHECKING([whether $PYTHON has NumPy])
    AS_IF(["$PYTHON" -c 'import numpy' >/dev/null 2>&1], [have_numpy=yes])
    AC_MSG_RESULT([$have_numpy])
  ])
])
AS_IF([test $have_python = no], [
  PYTHON=:
  AC_MSG_NOTICE([the Python package frond is skipped: $frond_python_why])
  frond_python_summary="no ($frond_python_why)"
], [test $have_numpy = no], [
  AC_MSG_WARN([$PYTHON has no NumPy: the Python package frond is installed, but importing it needs NumPy (Debian: python3-numpy), and its tests will be skipped])
  frond_python_summary="yes, $PYTHON, without NumPy (install python3-numpy), into $frond_pythondir"
], [
  frond_python_summary="yes, $PYTHON with NumPy, into $frond_pythondir"
])
AM_CONDITIONAL([HAVE_PYTHON], [test $have_python = yes])

dnl ---- the API reference (make doc): Doxygen over the public headers -----------
dnl Optional: without doxygen everything builds and `make doc` says what to install.
AC_CHECK_PROGS([DOXYGEN], [doxygen])
AC_CONFIG_FILES([doc/Doxyfile])

dnl ---- what libfrond links ------------------------------------------------------------
dnl One list for libtool's link of libfrond (Makefile.am) and frond.pc's
dnl Libs.private, so that a static link through pkg-config gets exactly what the
dnl build linked.  PETSc is in it only when the back end is linked in (static-only
dnl builds); otherwise it is the module frond-petsc, which libfrond loads.  Gmsh is
dnl linked only into the helper frond-qmesh, PLplot into nothing.
FROND_PETSC_LINKED_LIBS=
AS_IF([test $have_petsc = yes && test "x$enable_shared" != xyes], [FROND_PETSC_LINKED_LIBS=$PETSC_LIBS])
FROND_DEP_LIBS=`echo $QHULL_LIBS $CAIRO_LIBS $CHOLMOD_LIBS $UMFPACK_LIBS $FROND_PETSC_LINKED_LIBS $LAPACK_LIBS`
AC_SUBST([FROND_DEP_LIBS])

AC_CONFIG_FILES([Makefile frond.pc lib/frond/version.h])
AC_OUTPUT

AC_MSG_NOTICE([
frond $PACKAGE_VERSION configuration
  compiler           $CC $CFLAGS $OPENMP_CFLAGS
  sanitizers         $enable_sanitizers
  LAPACK/BLAS        $LAPACK_LIBS
  Check (tests)      $have_check
  Qhull (qhull_r)    $have_qhull
  CHOLMOD            $frond_cholmod_summary
  UMFPACK            $frond_umfpack_summary
  PETSc              $have_petsc
  Gmsh               $frond_gmsh_summary
  PLplot             $have_plplot
  cairo              $have_cairo
  python3 (bench)    $PYTHON3
  Python package     $frond_python_summary
  Doxygen (make doc) ${DOXYGEN:-no (install doxygen for the API reference)}
  licence            $frond_licence
])
