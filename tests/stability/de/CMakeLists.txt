fedem_add_test_folder(KIND stability MODULE de)
