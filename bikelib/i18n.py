"""The languages of the library's words in figures: English, and Brazilian Portuguese for the book's
Portuguese edition.

The words that the plotting functions write into a figure (axis labels, legends, titles) are
marked in the code with ``_``, the name they give :func:`translate`, which looks them up in the library's gettext catalogue,
``bikelib/locales/<language>/LC_MESSAGES/bikelib.po``: the same kind of catalogue, read the
same way (polib), as the book's prose (``locales/``). Each plotting function takes a
``language``; left ``None``, it is :func:`language`, the environment's ``BIKELIB_LANGUAGE``
(which the Portuguese edition's build sets) or English. Numbers and symbols are not
translated: decimal points stay points, as in the thesis.
"""

from __future__ import annotations

import functools
import os
from pathlib import Path

from .errors import ArgumentError, ArgumentTypeError
from .validation import short_repr

__all__ = [
    "LANGUAGES",
    "LANGUAGE_ENV",
    "language",
    "set_language",
    "catalogue_path",
    "translations",
    "translate",
    "N_",
]

#: The languages of the library's words, English (the source) and Brazilian Portuguese.
LANGUAGES = ("en", "pt_BR")
#: The environment variable that sets the default language of the figures.
LANGUAGE_ENV = "BIKELIB_LANGUAGE"


def language(value: str | None = None) -> str:
    """The language to write in: ``value`` if given, else ``$BIKELIB_LANGUAGE``, else ``"en"``.

    Parameters
    ----------
    value
        One of :data:`LANGUAGES`, or ``None``.

    Returns
    -------
    str
        One of :data:`LANGUAGES`.

    Raises
    ------
    bikelib.errors.ArgumentError
        For a language the library does not have (naming where it came from).

    Examples
    --------
    >>> language("pt_BR"), language("en")
    ('pt_BR', 'en')
    >>> language("fr")
    Traceback (most recent call last):
    ...
    bikelib.errors.ArgumentError: language = 'fr': must be one of 'en', 'pt_BR'
    """
    name = "language"
    if value is None:
        value, name = os.environ.get(LANGUAGE_ENV) or "en", f"${LANGUAGE_ENV}"
    if not isinstance(value, str):
        raise ArgumentTypeError(
            f"{name} = {short_repr(value)}: must be a language name, one of 'en', 'pt_BR'"
        )
    if value not in LANGUAGES:
        raise ArgumentError(f"{name} = {short_repr(value)}: must be one of 'en', 'pt_BR'")
    return value


def set_language(value: str) -> None:
    """Make ``value`` the language of the library's words from now on, in this process and the
    processes it starts: it sets ``$BIKELIB_LANGUAGE``. The Portuguese edition's notebooks call it
    in their first cell, so that they speak Portuguese in JupyterLab as on the site.

    Parameters
    ----------
    value
        One of :data:`LANGUAGES`.

    Raises
    ------
    bikelib.errors.ArgumentError
        For a language the library does not have; the language in effect does not change.

    Examples
    --------
    >>> before = language()
    >>> set_language("pt_BR")
    >>> language(), translate("speed v [m/s]")
    ('pt_BR', 'velocidade v [m/s]')
    >>> set_language(before)
    """
    os.environ[LANGUAGE_ENV] = language(value)


def catalogue_path(language_: str) -> Path:
    """Where the library's catalogue of a language is.

    Parameters
    ----------
    language_
        One of :data:`LANGUAGES`.

    Returns
    -------
    pathlib.Path
        ``bikelib/locales/<language>/LC_MESSAGES/bikelib.po``, in the installed package.

    Examples
    --------
    >>> catalogue_path("pt_BR").relative_to(catalogue_path("pt_BR").parents[3]).as_posix()
    'locales/pt_BR/LC_MESSAGES/bikelib.po'
    """
    return Path(__file__).parent / "locales" / language(language_) / "LC_MESSAGES" / "bikelib.po"


@functools.cache
def translations(language_: str) -> dict[str, str]:
    """The library's translated words in a language.

    Fuzzy (outdated) and empty translations are left out: their English is shown.

    Parameters
    ----------
    language_
        One of :data:`LANGUAGES`.

    Returns
    -------
    dict
        English to the language (empty for English).

    Examples
    --------
    >>> translations("pt_BR")["speed v [m/s]"]
    'velocidade v [m/s]'
    >>> translations("en")
    {}
    """
    if language(language_) == "en":
        return {}
    import polib

    return {
        e.msgid: e.msgstr
        for e in polib.pofile(str(catalogue_path(language_)))
        if e.msgstr and not e.obsolete and "fuzzy" not in e.flags
    }


def translate(text: str, language_: str | None = None) -> str:
    """``text`` (English, a figure's words) in the language of ``language_`` (:func:`language`).

    Parameters
    ----------
    text
        The English words, a literal of the library's code (the catalogue's message).
    language_
        One of :data:`LANGUAGES`, or ``None`` for :func:`language`.

    Returns
    -------
    str
        The translation, or ``text`` if it has none (or in English).

    Examples
    --------
    >>> translate("speed v [m/s]", "pt_BR"), translate("speed v [m/s]", "en")
    ('velocidade v [m/s]', 'speed v [m/s]')
    """
    return translations(language(language_)).get(text, text)


def N_(text: str) -> str:
    """Mark ``text`` as a message of the catalogue where it is written, to be translated where it is shown.

    The gettext convention for words defined in one place and shown in another (the
    explorer's slider names, translated by :func:`bikelib.javascript.site_constants`).

    Parameters
    ----------
    text
        The English words.

    Returns
    -------
    str
        ``text`` itself.

    Examples
    --------
    >>> N_("trail"), translate(N_("trail"), "pt_BR")
    ('trail', 'trilha')
    """
    return text
