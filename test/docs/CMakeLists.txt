# The shell blocks of README.md and docs/*.md, run as written with the install
# tree's omni on PATH (docs/architecture.md, "Commands in the docs"):
# docs_markers fails on a shell block with no doc-test marker, docs_lines runs
# every block marked to run (`make test` installs before it tests).
set(OMNI_DOC_LINES ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_lines.py
  --repo ${PROJECT_SOURCE_DIR}
  --bin ${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
add_test(NAME docs_markers COMMAND /usr/bin/python3 ${OMNI_DOC_LINES} --markers-only)
add_test(NAME docs_lines COMMAND /usr/bin/python3 ${OMNI_DOC_LINES})
set_tests_properties(docs_lines PROPERTIES TIMEOUT 300)
