import pytest

from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library


@pytest.fixture(scope="session")
def lexicon():
    return load_lexicon()


@pytest.fixture(scope="session")
def library():
    return load_library()
