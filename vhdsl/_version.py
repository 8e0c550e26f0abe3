__version__ = "0.1.0"

#: Where the documentation (docs/ of the repository) is published: SARIF's
#: ``informationUri`` and each rule's ``helpUri`` point into it (rules.md#vh203).
DOCS_URL = "https://github.com/vhdsl/vhdsl/blob/main/docs"
