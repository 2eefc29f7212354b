"""The two places that know the store's and the face's real classes, each behind a port of
:mod:`fapreview.app.model.ports`: the store adapter (no Qt) and the render adapter (QtGui only,
for QImage)."""
