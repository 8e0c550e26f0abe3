"""`vhc view`: a page on 127.0.0.1 that plays a motion in X_ITE and shows its curves
and diagnostics, reloading when the file changes.

:mod:`.server` is the HTTP side (standard library only), ``page/`` the page it
serves, and ``node_modules/x_ite`` (installed by ``install.sh`` from the pinned
``package-lock.json``) the X3D browser; :mod:`.assets` finds it. Like the back ends,
this part reads the IR; the command hands it the function that checks a file.
"""
