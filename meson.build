project(
  'quatnav',
  'c',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>= 1.1.0',
  default_options: ['buildtype=release', 'b_ndebug=if-release', 'warning_level=2', 'werror=true', 'b_lto=true'],
)

py = import('python').find_installation(pure: false)
numpy_dep = dependency('numpy')
m_dep = meson.get_compiler('c').find_library('m', required: false)
# the thread layer (python/quatnav/_ext/threads.c) calls POSIX threads, except on Windows,
# where it calls Win32's: MinGW's pthreads would tie the module to libwinpthread-1.dll
threads_dep = host_machine.system() == 'windows' ? declare_dependency() : dependency('threads')

# The C core (c/), compiled into the extension; the binding adds no math.
core_inc = include_directories('c/include')
core_src = files('c/src/attitude/attitude.c')
vn_src = files(
  'c/src/vn/ascii.c',
  'c/src/vn/binary_layout.c',
  'c/src/vn/binary_values.c',
  'c/src/vn/binary_writer.c',
  'c/src/vn/checksum.c',
  'c/src/vn/errors.c',
  'c/src/vn/line_scan.c',
  'c/src/vn/messages.c',
  'c/src/vn/number.c',
  'c/src/vn/reasons.c',
  'c/src/vn/stream.c',
)
# a * b + c stays two roundings, as in the C tests' strict C99 build: the same bits
# from the vector kernels (their FMAs are written out) and on targets with FMA
core_args = meson.get_compiler('c').get_supported_arguments('-ffp-contract=off')

py.extension_module(
  '_ext',
  'python/quatnav/_ext/module.c',
  'python/quatnav/_ext/direct.c',
  'python/quatnav/_ext/gufuncs.c',
  'python/quatnav/_ext/threads.c',
  'python/quatnav/_ext/vn_parallel.c',
  'python/quatnav/_ext/vn_reader.c',
  'python/quatnav/_ext/vn_records.c',
  'python/quatnav/_ext/vn_rows.c',
  'python/quatnav/_ext/vn_stream.c',
  'python/quatnav/_ext/vn_tables.c',
  'python/quatnav/_ext/vn_writer.c',
  core_src,
  vn_src,
  include_directories: core_inc,
  c_args: core_args,
  dependencies: [numpy_dep, m_dep, threads_dep],
  subdir: 'quatnav',
  install: true,
)

py.install_sources(
  'python/quatnav/__init__.py',
  'python/quatnav/_api.py',
  'python/quatnav/_attitude.py',
  'python/quatnav/_euler.py',
  'python/quatnav/_jacobians.py',
  'python/quatnav/_kinematics.py',
  'python/quatnav/_operations.py',
  'python/quatnav/_threads.py',
  'python/quatnav/_uncertainty.py',
  'python/quatnav/interop.py',
  'python/quatnav/vn.py',
  'python/quatnav/cli.py',
  'python/quatnav/_convert.py',
  'python/quatnav/dask.py',
  'python/quatnav/simulate.py',
  'python/quatnav/ros.py',
  'python/quatnav/_view.py',
  'python/quatnav/_view.js',
  'python/quatnav/py.typed',
  subdir: 'quatnav',
)
