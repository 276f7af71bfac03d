"""The exit statuses of ``tcontact``, in one place for every subcommand (nothing imported here).

0 ok, 2 usage, 3 invalid input (also a file that cannot be read or written), 4 not converged,
5 a study or comparison with failed cases (their rows say why), 130 interrupted (Ctrl-C),
141 output pipe closed by the reader.
"""

EXIT_OK, EXIT_USAGE, EXIT_INVALID, EXIT_NOT_CONVERGED = 0, 2, 3, 4
#: Some cases of a study (``sweep``, ``compare --sweep``) failed; the others were stored.
EXIT_CASES_FAILED = 5
#: Ctrl-C (128 + SIGINT), as a shell reports a process ended by it.
EXIT_INTERRUPTED = 130
#: The reader of stdout went away (128 + SIGPIPE), as a shell reports it.
EXIT_BROKEN_PIPE = 141
