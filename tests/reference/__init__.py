"""The field as version 0.3.0 computed it: numpy, vectorised over points, frozen here as the
oracle of ``tests/test_kernel.py``. The product computes every equation once, in
:mod:`fingerflow.kernel`; nothing outside the tests imports this package."""
