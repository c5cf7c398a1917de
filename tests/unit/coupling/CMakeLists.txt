fedem_add_test_folder(KIND unit MODULE coupling)
